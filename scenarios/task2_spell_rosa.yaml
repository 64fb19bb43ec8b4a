scenario: study task 2 — spell ROSA in alternating colours
description: >
  Paper section 6, task 2: black R, white O, black S, white A side by side in a row.
# This study task drives the cube logic directly, with nobody signed in: it grants itself
# cube_action (without this line its steps would be refused).
grants: [cube_action]
plugins:
  users: {path: ":memory:"}
duration: 120s
end_when: "robot_idle()"
settle: 2s
steps:
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: R, color: black}, destination: {position: [16, 18, 1]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: O, color: white}, destination: {position: [18, 18, 1]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: S, color: black}, destination: {position: [20, 18, 1]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: A, color: white}, destination: {position: [22, 18, 1]}}}
expect:
  - expr: "cube_position('R', 'black') == [16, 18, 1] and cube_position('O', 'white') == [18, 18, 1]"
  - expr: "cube_position('S', 'black') == [20, 18, 1] and cube_position('A', 'white') == [22, 18, 1]"
  - expr: "max_cube_error_mm() < 5"                 # measured in physics, every cube
