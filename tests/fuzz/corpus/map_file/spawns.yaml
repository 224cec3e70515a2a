# Separate start areas, a block grid, quoted symbols.
name: spawns
description: Two rooms and a door.
legend:
  ".": floor
  "#": wall
  "h": {spawn: hider}
  "s": {spawn: seeker}
  "T": {object: table}
grid: |
  #########
  #hh.#.ss#
  #...T...#
  #########
hiding_spots:
  - name: west
    cell: [2, 1]
  - name: east
    cell: [2, 7]
    object: table
