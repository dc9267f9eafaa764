"""The lowest layer: value types, the seed bank, the field-schema helper, arena and obstacle
geometry, the e-puck's numbers, the stack registry, SE(2) frames and the layer table itself."""
