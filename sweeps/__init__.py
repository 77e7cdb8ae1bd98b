"""Sweep definitions (*.toml) and their job running: sweeps.sweep (parameter
sweeps) and sweeps.fidelity (the fidelity ladder) turn a definition into jobs
for sweeps.runner, which runs, resumes and records them."""
