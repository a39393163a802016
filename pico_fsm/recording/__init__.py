"""Recordings of runs for Foxglove and ROS tools (MCAP). Needs the optional ``mcap`` package,
imported only when a recorder is opened: ``pip install 'pico-fsm[record]'``."""

from pico_fsm.recording.recorder import (
    INSTALL_HINT,
    TOPICS,
    Recorder,
    RecordParams,
    load_record_params,
)

__all__ = ["INSTALL_HINT", "TOPICS", "RecordParams", "Recorder", "load_record_params"]
