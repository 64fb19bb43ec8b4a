scenario: study task 3 — build a 3-2-1 pyramid, black-white-black
description: >
  Paper section 6, task 3: three black cubes touching in a row, two white ones each across
  two of them, and a black one on top across the two white ones.
# This study task drives the cube logic directly, with nobody signed in: it grants itself
# cube_action (without this line its steps would be refused).
grants: [cube_action]
plugins:
  users: {path: ":memory:"}
duration: 180s
end_when: "robot_idle()"
settle: 2s
steps:
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: A, color: black}, destination: {position: [16, 18, 1]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: B, color: black}, destination: {position: [18, 18, 1]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: C, color: black}, destination: {position: [20, 18, 1]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: E, color: white}, destination: {position: [17, 18, 2]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: M, color: white}, destination: {position: [19, 18, 2]}}}
  - {at: 0.5s, topic: cube_action,
     message: {source: {letter: T, color: black}, destination: {position: [18, 18, 3]}}}
expect:
  - expr: "cube_position('T', 'black') == [18, 18, 3]"
  - expr: "cube_position('E', 'white') == [17, 18, 2] and cube_position('M', 'white') == [19, 18, 2]"
  - expr: "max_cube_error_mm() < 5"                 # measured in physics after 2 s more
