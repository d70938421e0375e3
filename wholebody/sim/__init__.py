"""PyBullet simulation of the full-body robot: backend, measured ZMP (two methods),
support polygon and fall detection. Never imports the controller."""
