name: bad-row
legend: {".": floor, "#": wall}
grid: |
  ###
  #.
  ###
hiding_spots:
  - {name: a, cell: [1, 1]}
