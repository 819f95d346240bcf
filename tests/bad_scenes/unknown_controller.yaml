controller: {type: flow}
