scenario: study task 1 — have RoSA give you a block
description: >
  Paper section 6, task 1, as a CubeAction straight to the cube logic (no speech, no
  gesture): the black T goes from the table to the user's hand (pick-give). With the MuJoCo
  backend the arm really lifts it and sets it down in the hand-over zone.
# This study task drives the cube logic directly, with nobody signed in: it grants itself
# cube_action (without this line its steps would be refused).
grants: [cube_action]
plugins:
  users: {path: ":memory:"}
duration: 60s
end_when: "robot_idle()"
settle: 2s
steps:
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: T, color: black}, destination: {position: [0, 0, 99]}}}
expect:
  - expr: "cube_position('T', 'black') == [0, 0, 99]"
  - expr: "cube_error_mm('T', 'black') < 40"        # in the hand-over zone, measured
  - expr: "max_cube_error_mm() < 5"                 # every other cube still where it was
