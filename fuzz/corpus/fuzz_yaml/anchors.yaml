%YAML 1.2
---
base: &b {x: 1, y: [1, 2, 3]}
derived:
  <<: *b
  z: !!str 3
list:
  - *b
  - "quoted: yes"
  - 'single ''q'''
  - ? complex
    : key
block: |
  line 1
  line 2
folded: >-
  folded
  text
nums: [0x1f, 0o17, 1_000, .inf, -.Inf, .nan, ~, null, 1e3]
...
