#!/usr/bin/env python3
"""idcal report in a real browser: builds the HTML reports of the shipped examples and loads each
in headless chromium.

Reports: a calibrate output of the shipped UR10 data (42 training / 18 test poses, in file order),
the committed paper run results/ur10_paper/20261215T064628Z, two Landgraf runs with error terms
(results/landgraf2021_best/...: terms and joint maps chosen by inner CV;
results/landgraf2021_series_d_joint_map/...: compliance + joint maps), a model bundle (idcal fit
configs/ur10_paper.yaml) and an evaluate output of it.

Per report, in chromium's DOM (--dump-dom):
  * every element with data-value and data-src holds the number of that file at data-key (JSON,
    calibration.yaml) or data-row / data-col (CSV), and the report's required keys are there;
  * the expected sections are there;
  * nothing is fetched: no script, no http(s) reference, every src a data: URI; chromium's
    network log (--log-net-log) shows no request made by the page; its console log
    (--enable-logging=stderr --v=0) shows no message of the page (errors, refused resources);
then a screenshot (--screenshot, 1280 x 4000) and a PDF (--print-to-pdf, the print stylesheet)
go to the artifact directory. A planted page with an external image and a console error must be
caught by the same checks (so they can fail).

Python 3 standard library only, plus chromium. Exit 0 when all pass, 1 on a failure, 77 (CTest's
SKIP_RETURN_CODE) when no chromium is installed.
"""

import argparse
import csv
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import time

SKIP = 77
TIMEOUT = 120
# Flags that keep chromium's own background traffic (updates, sync) out of the network log.
QUIET = ["--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run", "--disable-default-apps", "--disable-extensions", "--mute-audio"]


def find_chromium(given):
    for name in [given, os.environ.get("CHROMIUM"), "chromium", "chromium-browser", "google-chrome"]:
        if name and shutil.which(name):
            return shutil.which(name)
    return None


class Dom(html.parser.HTMLParser):
    """The elements of a dumped DOM: (tag, attributes, text before its first child or end)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.elements = []
        self.open = None

    def handle_starttag(self, tag, attrs):
        self.elements.append([tag, dict(attrs), ""])
        self.open = self.elements[-1]

    def handle_endtag(self, tag):
        self.open = None

    def handle_data(self, data):
        if self.open is not None:
            self.open[2] += data


def parse_calibration_yaml(path):
    """The parts of calibration.yaml the report cites: top-level and one-level-nested scalars and
    the parameters' flow maps (a minimal reader: the standard library has no YAML)."""
    tree, section = {}, None
    for line in open(path, encoding="utf-8"):
        if line.startswith("#") or not line.strip():
            continue
        m = re.match(r"^  - \{(.*)\}\s*$", line)
        if m and section == "parameters":
            item = {}
            for key, value in re.findall(r'(\w+): ("[^"]*"|[^,]+)', m.group(1)):
                item[key] = value.strip().strip('"')
            tree["parameters"].append(item)
            continue
        m = re.match(r"^(\s*)(\w+):\s*(.*?)\s*$", line)
        if not m:
            continue
        indent, key, value = m.groups()
        if not indent:
            section = key
            tree[key] = value.strip('"') if value else ([] if key == "parameters" else {})
        elif isinstance(tree.get(section), dict):
            tree[section][key] = value.strip('"')
    return tree


class Sources:
    """The files of one output directory, loaded on demand."""

    def __init__(self, directory):
        self.directory = directory
        self.cache = {}

    def load(self, src):
        if src not in self.cache:
            path = os.path.join(self.directory, src)
            if src.endswith(".json"):
                self.cache[src] = json.load(open(path, encoding="utf-8"))
            elif src.endswith(".yaml"):
                self.cache[src] = parse_calibration_yaml(path)
            else:
                self.cache[src] = list(csv.reader(open(path, encoding="utf-8", newline="")))
        return self.cache[src]

    def value(self, src, key):
        node = self.load(src)
        for step in key.split("."):
            node = node[int(step)] if isinstance(node, list) else node[step]
        return node

    def cell(self, src, row, col):
        rows = self.load(src)
        return rows[row][rows[0].index(col)]


def same_number(text, value):
    try:
        return float(text) == float(value)
    except (TypeError, ValueError):
        return False


def check_numbers(dom, sources, failures):
    """Every element with data-src against its file; returns the keys checked."""
    checked = set()
    for tag, attrs, text in dom.elements:
        if "data-value" not in attrs or "data-src" not in attrs:
            continue
        src, raw = attrs["data-src"], attrs["data-value"]
        try:
            if "data-key" in attrs:
                key = attrs["data-key"]
                expected = sources.value(src, key)
                name = f"{src}:{key}"
            else:
                row, col = int(attrs["data-row"]), attrs["data-col"]
                expected = sources.cell(src, row, col)
                name = f"{src}:{row}:{col}"
        except (KeyError, IndexError, ValueError) as e:
            failures.append(f"{src} {attrs}: not found in the file ({e!r})")
            continue
        if not same_number(raw, expected):
            failures.append(f"{name}: page says {raw}, the file {expected!r}")
        elif key_is_mm(name) and text.strip() != fixed3(float(expected)):
            failures.append(f"{name}: shown as {text.strip()!r}, expected {fixed3(float(expected))}")
        checked.add(name)
    return checked


def key_is_mm(name):
    return name.endswith("_mm") and ":" in name


def fixed3(v):
    s = f"{v:.3f}"
    return "0.000" if s == "-0.000" else s


def static_checks(text, failures):
    """The page's own text: nothing that would fetch or run anything."""
    if re.search(r"<script", text, re.I):
        failures.append("a <script> element")
    for m in re.finditer(r"https?://", text):
        failures.append(f"an http(s) reference: {text[max(0, m.start() - 40):m.start() + 40]!r}")
    for m in re.finditer(r"\s(src|href|xlink:href|action|poster)=\"([^\"]*)\"", text):
        attr, value = m.groups()
        if not (value.startswith("data:image/png;base64,") or (attr == "href" and value.startswith("#"))):
            failures.append(f"{attr}={value[:60]!r} is not a data: URI or an anchor")
    for m in re.finditer(r"url\(([^)]*)\)", text):
        if not m.group(1).startswith("#"):
            failures.append(f"a CSS url({m.group(1)[:40]})")
    if "@import" in text:
        failures.append("a CSS @import")


def page_requests(netlog_path, page_url):
    """URLs the page requested (chromium's own requests have initiator 'not an origin')."""
    try:
        log = json.load(open(netlog_path, encoding="utf-8"))
    except (OSError, ValueError):
        # chromium may leave the log without its closing brackets when killed; read the events.
        text = open(netlog_path, encoding="utf-8", errors="replace").read()
        urls = re.findall(r'"initiator":"(?!not an origin)[^"]*"[^}]*"url":"([^"]+)"', text)
        return [u for u in urls if u != page_url]
    urls = []
    for event in log.get("events", []):
        params = event.get("params") or {}
        if "url" in params and "initiator" in params and params["initiator"] != "not an origin":
            if params["url"] != page_url:
                urls.append(params["url"])
    return urls


def console_messages(stderr):
    """The page's console messages and refusals in chromium's log."""
    return [line for line in stderr.splitlines()
            if ":CONSOLE" in line or "Refused to" in line or "Uncaught" in line]


def run_chromium(chromium, profile, args, url):
    cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", f"--user-data-dir={profile}"] + QUIET + args + [url]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT)


def browser_checks(chromium, work, name, path, failures):
    """Loads the page: DOM, network and console; returns the parsed DOM."""
    url = "file://" + os.path.abspath(path)
    netlog = os.path.join(work, name + ".netlog.json")
    result = run_chromium(chromium, os.path.join(work, "profile"),
                          ["--dump-dom", "--enable-logging=stderr", "--v=0", f"--log-net-log={netlog}"], url)
    if result.returncode != 0 or "<html" not in result.stdout:
        failures.append(f"chromium --dump-dom failed ({result.returncode}): {result.stderr[-400:]}")
    for request in page_requests(netlog, url):
        failures.append(f"the page requested {request}")
    for line in console_messages(result.stderr):
        failures.append(f"console: {line.strip()[:200]}")
    dom = Dom()
    dom.feed(result.stdout)
    return dom


def render_artifacts(chromium, work, artifacts, name, path, failures):
    url = "file://" + os.path.abspath(path)
    shot = os.path.join(artifacts, name + ".png")
    pdf = os.path.join(artifacts, name + ".pdf")
    profile = os.path.join(work, "profile")
    run_chromium(chromium, profile, ["--hide-scrollbars", f"--screenshot={shot}", "--window-size=1280,4000"], url)
    if not os.path.exists(shot) or open(shot, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
        failures.append(f"no screenshot {shot}")
    run_chromium(chromium, profile, [f"--print-to-pdf={pdf}", "--no-pdf-header-footer"], url)
    pages = 0
    if os.path.exists(pdf) and open(pdf, "rb").read(5) == b"%PDF-":
        pages = len(re.findall(rb"/Type\s*/Page[^s]", open(pdf, "rb").read()))
    if pages == 0:
        failures.append(f"no printable PDF {pdf}")
    return shot, pages


def idcal(binary, args, cwd):
    result = subprocess.run([binary] + args, capture_output=True, text=True, cwd=cwd, timeout=TIMEOUT)
    if result.returncode != 0:
        raise RuntimeError(f"idcal {' '.join(args)} failed ({result.returncode}): {result.stderr}")
    return result.stdout


def make_inputs(binary, source, work):
    """The calibrate, bundle and evaluate outputs the reports are made of (the runs are committed)."""
    data = os.path.join(source, "data", "ur10", "ur10_laser_tracker.csv")
    lines = open(data, encoding="utf-8").read().splitlines()
    with open(os.path.join(work, "ur10_train.csv"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines[:43]) + "\n")
    with open(os.path.join(work, "ur10_test.csv"), "w", encoding="utf-8") as f:
        f.write("\n".join([lines[0]] + lines[43:]) + "\n")
    calibrate = os.path.join(work, "ur10_calibrate")
    idcal(binary, ["calibrate", "--train", os.path.join(work, "ur10_train.csv"), "--test",
                   os.path.join(work, "ur10_test.csv"), "--model", "mcpc", "--out", calibrate], source)
    bundle = os.path.join(work, "ur10_bundle")
    idcal(binary, ["fit", "configs/ur10_paper.yaml", "--out", bundle], source)
    evaluate = os.path.join(work, "ur10_evaluate")
    idcal(binary, ["evaluate", "--model", bundle, "--poses", data, "--register", "10", "--out", evaluate], source)
    return calibrate, bundle, evaluate


# name, directory (relative to the source tree unless absolute), sections, required keys.
def reports(source, calibrate, bundle, evaluate):
    calibration_keys = ["metrics.json:train.mean_mm", "metrics.json:test.p95_mm", "metrics.json:train.max_mm",
                        "metrics.json:nominal_train.mean_mm", "metrics.json:nominal_test.rms_mm",
                        "metrics.json:identifiability.condition_number", "metrics.json:identifiability.o1",
                        "calibration.yaml:parameters.0.delta", "calibration.yaml:parameters.0.stddev"]
    run_keys = ["metrics.json:nominal.test.mean_mm", "metrics.json:geometric.test.mean_mm",
                "metrics.json:calibration.0.in_sample.mean_mm", "metrics.json:calibration.0.identifiability.rank"]
    return [
        ("ur10_calibrate", calibrate,
         ["errors", "poses", "parameters", "identifiability", "outliers", "coverage", "spectrum", "figures"],
         calibration_keys),
        ("ur10_paper", "results/ur10_paper/20261215T064628Z",
         ["errors", "poses", "identifiability", "learners", "paired", "ablation", "figures", "tables"],
         run_keys + ["metrics.json:learners.0.compensated.test.mean_mm",
                     "metrics.json:ablation.cells.0.test.compensated_mean_mm",
                     "metrics.json:paired_comparisons.0.compensated_mean_mm.wilcoxon_p",
                     "tables/per_axis_errors.csv:1:geometric mean [mm]"]),
        ("landgraf_terms", "results/landgraf2021_best/20261222T042106Z",
         ["errors", "poses", "identifiability", "coverage", "spectrum", "learners", "paired", "terms", "figures"],
         run_keys + ["metrics.json:calibration.0.map.splits.0.cv_rms_mm",
                     "metrics.json:calibration.0.selection.nested_test_mean_mm",
                     "metrics.json:calibration.0.registration.mean_mm",
                     "metrics.json:calibration.0.term_reach.workspace_max_mm"]),
        ("landgraf_joint_map", "results/landgraf2021_series_d_joint_map/20261222T021243Z",
         ["errors", "identifiability", "outliers", "tables"], run_keys),
        ("ur10_bundle", bundle, ["parameters", "identifiability", "coverage"],
         ["bundle.json:training_poses", "bundle.json:robot.joints.0.lower",
          "calibration.yaml:identifiability.condition_number", "calibration.yaml:parameters.9.value"]),
        ("ur10_evaluate", evaluate, ["errors", "poses", "identifiability", "outliers", "coverage"],
         ["metrics.json:nominal.mean_mm", "metrics.json:geometric.p95_mm", "metrics.json:compensated.max_mm",
          "metrics.json:rms_per_axis_mm.geometric.0", "metrics.json:reregistration.mean_mm"]),
    ]


def check_report(chromium, work, artifacts, name, directory, path, sections, keys):
    failures = []
    text = open(path, encoding="utf-8").read()
    static_checks(text, failures)
    dom = browser_checks(chromium, work, name, path, failures)
    ids = {attrs.get("id") for tag, attrs, _ in dom.elements if tag == "section"}
    for section in sections:
        if section not in ids:
            failures.append(f"no section #{section}")
    checked = check_numbers(dom, Sources(directory), failures)
    for key in keys:
        if key not in checked:
            failures.append(f"no number from {key}")
    shot, pages = render_artifacts(chromium, work, artifacts, name, path, failures)
    return failures, len(checked), shot, pages


def negative_control(chromium, work):
    """A page that fetches an image and logs an error: the checks must catch both."""
    path = os.path.join(work, "planted.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write('<!DOCTYPE html><html><body><img src="http://example.invalid/x.png">'
                '<script>console.error("planted")</script></body></html>')
    failures = []
    static_checks(open(path, encoding="utf-8").read(), failures)
    static = len(failures)
    browser_checks(chromium, work, "planted", path, failures)
    dynamic = failures[static:]
    fetched = any("requested http://example.invalid" in f for f in dynamic)
    logged = any("planted" in f for f in dynamic)
    return static > 0 and fetched and logged, failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--idcal", required=True, help="the idcal executable")
    parser.add_argument("--source", required=True, help="the source tree (results/, data/, configs/)")
    parser.add_argument("--artifacts", required=True, help="where reports, screenshots and PDFs go")
    parser.add_argument("--chromium", help="the browser (default: chromium on PATH, or $CHROMIUM)")
    args = parser.parse_args()
    chromium = find_chromium(args.chromium)
    if chromium is None:
        print("SKIPPED: no chromium found (apt-get install chromium, or set CHROMIUM); the reports "
              "were not checked in a browser")
        return SKIP
    version = subprocess.run([chromium, "--version"], capture_output=True, text=True).stdout.strip()
    print(f"browser: {version} ({chromium})")
    artifacts = os.path.abspath(args.artifacts)
    work = os.path.join(artifacts, "work")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    binary = os.path.abspath(args.idcal)
    calibrate, bundle, evaluate = make_inputs(binary, args.source, work)

    ok, planted = negative_control(chromium, work)
    print(f"negative control (external image, console error): {'caught' if ok else 'NOT CAUGHT'}")
    all_failures = [] if ok else ["the checks did not catch the planted page: " + "; ".join(planted)]
    for name, directory, sections, keys in reports(args.source, calibrate, bundle, evaluate):
        directory = directory if os.path.isabs(directory) else os.path.join(args.source, directory)
        out = os.path.join(artifacts, name + ".html")
        if os.path.exists(out):
            os.remove(out)
        start = time.perf_counter()
        idcal(binary, ["report", directory, "--out", out], args.source)
        seconds = time.perf_counter() - start
        failures, numbers, shot, pages = check_report(chromium, work, artifacts, name, directory, out,
                                                      sections, keys)
        print(f"{name}: {os.path.getsize(out)} bytes, written in {seconds * 1000:.0f} ms; "
              f"{numbers} numbers equal to their files; {pages} PDF pages; screenshot {shot}; "
              f"{'ok' if not failures else 'FAILED'}")
        for f in failures[:30]:
            print(f"  {name}: {f}")
        all_failures += [f"{name}: {f}" for f in failures]
    print(f"{len(all_failures)} failures")
    return 1 if all_failures else 0


if __name__ == "__main__":
    sys.exit(main())
