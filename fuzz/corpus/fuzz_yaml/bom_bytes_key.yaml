# Beyond the paper: Gaussian-process r grid:
 þÿÿôearner.C: [0.3, 1.0, 3.0, 1EEEEEEEEEEEEEEEEEEEEEEEEEEEEEEEearners:s: sgdr]
 65]
