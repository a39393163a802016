"""Pictures: scans, perception plots, trajectories, animations."""
