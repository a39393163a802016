"""pico_fsm: a simulated PICO robot solving mazes with the EMC 2013 Group 11 architecture."""

__version__ = "0.1.0"
