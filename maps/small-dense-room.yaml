name: small-dense-room
description: >
  A small lab room, 4.2 m by 4.2 m (14 x 14 cells inside the walls), with twelve pieces of
  furniture placed densely, so that the free space is a web of short one- and two-cell lanes
  between objects. Models the small-dense-room environment of the paper, which is also the layout
  the real-world lab demonstration resembles. The hider starts in the north-west corner and the
  seeker in the south-east corner. Six hiding spots (one hider strategy each), all next to an
  object and out of sight from most of the room.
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
  "B": {object: bookshelf}
  "W": {object: bin}
  "C": {object: cabinet}
  "T": {object: table}
  "L": {object: workbench}
  "D": {object: desk}
  "A": {object: armchair}
  "P": {object: plant}
  "K": {object: coffee-table}
  "U": {object: sofa}
  "R": {object: printer}
  "X": {object: boxes}
grid: |
  ################
  #hhh..BBBBBWCC.#
  #hhh........CC.#
  #hhh...........#
  #...TTT...LLLL.#
  #...TTT........#
  #..............#
  #AA.....DDD..PP#
  #AA.....DDD..PP#
  #...KKK........#
  #..........XX..#
  #.UUUUU....XX..#
  #.UUUUU...sss..#
  #......RR.sss..#
  #......RR.sss..#
  ################
hiding_spots:
  - name: behind-cabinet
    cell: [1, 14]
    object: cabinet
  - name: behind-workbench
    cell: [5, 12]
    object: workbench
  - name: behind-desk
    cell: [9, 9]
    object: desk
  - name: behind-sofa
    cell: [13, 4]
    object: sofa
  - name: beside-armchair
    cell: [9, 1]
    object: armchair
  - name: behind-boxes
    cell: [11, 13]
    object: boxes
