name: crossroad
description: >
  Four hallways, three cells (0.9 m) wide, meet at a single crossroad in the middle of a 31 x 31
  cell grid (9.3 m); everything outside the hallways is wall. Each hallway ends in different
  objects and geometry. North opens into a meeting room with a long table, a whiteboard and a
  plant. East ends in a T junction whose two dead ends hold a cabinet and a stack of boxes. South
  widens into a lounge with a sofa and a bookshelf. West bends north in an L to a row of lockers,
  with a bin in the bend. Models the crossroad environment of the paper, where the crossing and
  the four hallway ends are the only places the hider's strategies part ways. The seeker starts in
  the crossing, the hider in the north or the west hallway. Eight hiding spots, two per hallway
  end.
cell_size: 0.3
connectivity: 8
field_of_view:
  angle: 90
  range: 8
legend:
  ".": floor
  "#": wall
  "h": {spawn: hider}
  "s": {spawn: seeker}
  "T": {object: meeting-table}
  "P": {object: plant}
  "Y": {object: whiteboard}
  "C": {object: cabinet}
  "X": {object: boxes}
  "U": {object: sofa}
  "B": {object: bookshelf}
  "L": {object: lockers}
  "W": {object: bin}
grid: |
  ###############################
  ########.............P.########
  ########Y....TTTTT...P.########
  ########Y....TTTTT.....########
  ########Y..............########
  ########...............########
  #LLL##########hhh##########.CC#
  #...##########hhh##########.CC#
  #...##########...##########...#
  #...##########...##########...#
  #...##########...##########...#
  #...##########...##########...#
  #...##########...##########...#
  #...##########...##########...#
  #...hh........sss.............#
  #...hh........sss.............#
  #W..hh........sss.............#
  ##############...##########...#
  ##############...##########...#
  ##############...##########...#
  ##############...##########...#
  ##############...##########.XX#
  ##############...##########.XX#
  ###########........B###########
  ###########........B###########
  ###########..UUUUU.B###########
  ###########..UUUUU.B###########
  ###########.........###########
  ###########.........###########
  ###########.........###########
  ###############################
hiding_spots:
  - name: behind-meeting-table
    cell: [1, 15]
    object: meeting-table
  - name: plant-corner
    cell: [1, 22]
    object: plant
  - name: behind-cabinet
    cell: [6, 27]
    object: cabinet
  - name: behind-boxes
    cell: [22, 27]
    object: boxes
  - name: behind-sofa
    cell: [27, 15]
    object: sofa
  - name: bookshelf-nook
    cell: [26, 18]
    object: bookshelf
  - name: by-the-lockers
    cell: [7, 2]
    object: lockers
  - name: bin-corner
    cell: [15, 1]
    object: bin
