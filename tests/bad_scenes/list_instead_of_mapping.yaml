tube: [1, 2]
robots: {}
