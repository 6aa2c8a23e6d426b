//! The scorecard's page (`score --html`, `calibrate --html`).
