type: object
description: "sweeps stage settings"
additionalProperties: false
default: {}
properties: {}
