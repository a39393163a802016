"""The simulator: maze files, the pymunk world with PICO, the simulated Hokuyo laser."""
