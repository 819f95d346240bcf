tube:
  radius: 2
robots:
  placement: []
