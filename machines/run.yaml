# Episode settings for `pico-fsm run`, `scenarios` and `batch`. Override with --set run.<key>=V.
episode:
  max_time_s: 600.0          # simulated seconds before the run ends with reason "timeout"
  stop_on_collision: false   # true: the first contact with a wall ends the run ("collision")
  progress_interval_s: 2.0   # wall seconds between progress lines on a terminal
  trajectory_every_ticks: 1  # keep every n-th tick in the trajectory log (1 = all)
