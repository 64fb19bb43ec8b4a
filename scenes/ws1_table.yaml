scene: ws1 table
description: >
  The metal table of WS1 (paper 4.1) with its 2.5 cm grid, the UR5e bolted at the far edge,
  and twelve 5 cm letter cubes — enough for the three study tasks of section 6 (hand over a
  block, spell ROSA in alternating colours, build a 3-2-1 pyramid black-white-black).
grid: {cell: 0.025, columns: 40, rows: 24, cube: 0.05}
robot_base: {x: 0.50, y: 0.72, yaw: -90}
cubes:
  - {letter: A, color: black, position: [10, 8, 1]}
  - {letter: B, color: black, position: [14, 8, 1]}
  - {letter: C, color: black, position: [18, 8, 1]}
  - {letter: R, color: black, position: [22, 8, 1]}
  - {letter: S, color: black, position: [26, 8, 1]}
  - {letter: T, color: black, position: [30, 8, 1]}
  - {letter: A, color: white, position: [10, 14, 1]}
  - {letter: E, color: white, position: [14, 14, 1]}
  - {letter: M, color: white, position: [18, 14, 1]}
  - {letter: O, color: white, position: [22, 14, 1]}
  - {letter: P, color: white, position: [26, 14, 1]}
  - {letter: U, color: white, position: [30, 14, 1]}
