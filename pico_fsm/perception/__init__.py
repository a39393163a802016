"""The seed's perception nodes: Smoothing, Averaging, Determine Position (extrema)."""
