# Episode settings for `pico-fsm run`, `scenarios` and `batch`. Override with --set run.<key>=V.
episode:
  max_time_s: 600.0          # simulated seconds before the run ends with reason "timeout"
  stop_on_collision: false   # true: the first contact with a wall ends the run ("collision")
  progress_interval_s: 2.0   # wall seconds between progress lines on a terminal
  trajectory_every_ticks: 1  # keep every n-th tick in the trajectory log (1 = all)

# Pictures of a run (pico-fsm run --gif / --perception-gif) and the live view (--view).
viz:
  gif_every_ticks: 8              # run.gif: one frame every n laser ticks (8 = 5 per simulated s)
  gif_fps: 10.0                   # run.gif playback frames per second (10: twice real time)
  gif_dpi: 50                     # run.gif resolution; with gif_size_in 6: 300×300 pixels
  gif_size_in: 6.0                # run.gif figure size, inches
  perception_gif_every_ticks: 40  # perception.gif: one frame every n ticks (40 = 1 per simulated s)
  perception_gif_fps: 10.0        # perception.gif playback frames per second
  perception_gif_dpi: 60          # perception.gif resolution
  perception_gif_y_max_m: 4.0     # top of the range axis, m (farther walls are clipped)
  view_every_ticks: 4             # live view: redraw every n ticks (paused: every tick)
