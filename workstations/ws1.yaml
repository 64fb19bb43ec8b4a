workstation: ws1
description: WS1 of the RoSA paper (4.1) — letter cubes on a 2.5 cm grid and a UR5e cobot
rate: 30
plugins:
  - use: scene
    config: {scene: ../scenes/ws1_table.yaml, calibration: ../calibration/ws1.yaml}
  - use: cubes
    config: {scene: ../scenes/ws1_table.yaml}
  - use: robot
    config: {backend: mujoco, scene: ../scenes/ws1_table.yaml}
blackboard:
  user: null
  user_name: ""
  last_attentive: null
  away_limit: 3.0
  intent_pending: null
charts:
  - ../behaviours/active_session.yaml
trees:
  - ../behaviours/commands.yaml
  - ../behaviours/attention_watch.yaml
run_trees:
  - attention_watch
trace:
  view: auto
  log_lines: 10
  hot_reload: true
