"""The measurements of scripts/plant_response.py (docs/engines.md, "Disagreements, each explained"),
one module per mode; the analysis they apply is in :mod:`wholebody.analysis`."""
