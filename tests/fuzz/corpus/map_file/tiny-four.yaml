name: tiny-four
cell_size: 0.25
connectivity: 4
field_of_view: {angle: 360, range: 3.5}
legend:
  ".": floor
  "#": wall
  "b": {spawn: both}
  "O": {object: box}
grid:
  - "#####"
  - "#b.O#"
  - "#..O#"
  - "#####"
hiding_spots:
  - {name: by-box, cell: [2, 2], object: box}
  - name: corner
    cell: [1, 1]
