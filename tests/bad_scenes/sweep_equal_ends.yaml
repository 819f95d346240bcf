scene: ../../scenes/paper_narrow.yaml
random: {count: 3, ranges: {controller.k2: [1.5, 1.5]}}
