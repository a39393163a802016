import sys

from pico_fsm.cli import main

sys.exit(main())
