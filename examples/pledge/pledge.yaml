# The Pledge algorithm as a pico_fsm machine: an example of a behaviour that is not PICO's seed
# design, made of this file and one small library module (pledge_lib.py). It runs on the same
# simulator and mazes:
#   pico-fsm run mazes/emc2013.yaml --machine examples/pledge/pledge.yaml
#   pico-fsm scenarios examples/pledge/scenarios
name: Pledge
description: Hold one heading; at a wall follow it on the right, counting turns; leave it when they add up to zero.
library: [pledge_lib.py]
defaults:  # every use of wall_ahead in this file
  wall_ahead: {distance_m: 0.5, half_width_deg: 30.0}
initial: Straight

states:
  - name: Straight
    description: Drive the heading PICO started with.
    during: [count_turning]  # the first tick also takes the heading to hold
    controller: {name: hold_heading, params: {speed_mps: 0.4, gain: 2.0, max_turn_rps: 1.0}}
  - name: Follow
    description: Wall on the right; every turn is added to the turn sum.
    on_enter: [start_following]
    during: [count_turning]
    controller:
      name: follow_right_wall
      params:
        clearance_m: 0.35        # half the free lane PICO looks for, and so its distance to the wall
        tight_clearance_m: 0.25  # half the lane where no wider one is free (off-centre, narrow)
        look_m: 0.8              # how far that lane must be free
        step_deg: 5.0
        right_deg: -100.0        # from the right...
        left_deg: 130.0          # ...round to the left: the rightmost free lane wins
        speed_mps: 0.3
        gain: 1.5                # turn rate per radian of the lane's bearing
        max_turn_rps: 1.2
        body_radius_m: 0.2       # PICO's disc (robot.yaml footprint_diameter_m / 2)
        stop_margin_m: 0.05      # never drive the body nearer than this to what is ahead
        slow_gain: 2.0           # speed cap, m/s per metre of room left ahead

transitions:
  - name: AtWall
    source: Straight
    dest: Follow
    conditions: [wall_ahead]
  - name: BackOnHeading
    source: Follow
    dest: Straight
    conditions: [{name: turn_sum_zero, params: {tolerance_deg: 10.0, away_deg: 45.0}}]
    unless: [wall_ahead]
