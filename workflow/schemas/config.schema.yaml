$schema: "https://json-schema.org/draft/2020-12/schema"
description: Workflow configuration of peh-acc (the physics lives in the scene files).
type: object
additionalProperties: false
properties:
  results:
    type: string
    description: folder of all results
    default: results
  scenes:
    type: object
    description: scene name -> scene YAML file (relative to the workflow folder)
    minProperties: 1
    additionalProperties:
      type: string
    propertyNames:
      pattern: "^[A-Za-z0-9_-]+$"
  studies:
    type: array
    description: electrode studies run on every scene
    minItems: 1
    uniqueItems: true
    items:
      type: string
      enum: [tip, length, free]
required: [scenes, studies]
