"""Detector plugins: open-vocabulary detection, 3D projection and track fusion."""
