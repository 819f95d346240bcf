tube: [1, 2
robots: 3
