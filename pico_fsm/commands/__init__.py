"""Subcommands of ``pico-fsm``: one module each (see ``pico_fsm/cli.py``)."""
