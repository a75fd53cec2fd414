$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  Workflow configuration of peh-acc: one study, a base scene fanned out over fluid
  conditions and electrode ranges. The physics lives in the scene files; every value
  here is a scene override (KEY.PATH -> value, as `--set` takes it) or a study choice.
type: object
additionalProperties: false
definitions:
  overrides:
    type: object
    description: scene overrides, KEY.PATH -> value (as `--set KEY.PATH=VALUE`)
    propertyNames:
      pattern: "^[a-z_]+(\\.[A-Za-z0-9_]+)*$"
properties:
  results:
    type: string
    description: folder of all results
    default: results
  name:
    type: string
    description: name of the study (results/<name>/...)
    pattern: "^[A-Za-z0-9_-]+$"
  scene:
    type: string
    description: base scene YAML (relative to the workflow folder)
  report:
    type: string
    description: the readable report's file name in the results folder
    pattern: "^[A-Za-z0-9_.-]+\\.md$"
    default: report.md
  accuracy_record:
    type: [string, "null"]
    description: >-
      an accuracy study's record (its accuracy_runs.json, relative to the workflow
      folder) whose errors of this study's level the report quotes; null: the report
      says the study's expected error is unknown (the workflow reads no benchmark record
      of its own accord)
    pattern: "\\.json$"
    default: null
  set:
    $ref: "#/definitions/overrides"
    description: overrides applied to every condition
    default: {}
  accuracy:
    type: string
    description: name of the accuracy level (a key of accuracy_levels)
  accuracy_levels:
    type: object
    description: accuracy level -> scene overrides (mesh, time step, tolerances)
    minProperties: 1
    additionalProperties:
      $ref: "#/definitions/overrides"
  conditions:
    type: object
    description: condition name -> scene overrides (inlet velocity, density, ...)
    minProperties: 1
    propertyNames:
      pattern: "^[A-Za-z0-9_-]+$"
    additionalProperties:
      $ref: "#/definitions/overrides"
  studies:
    type: array
    description: electrode studies ranked on every condition
    minItems: 1
    uniqueItems: true
    items:
      type: string
      enum: [tip, length, free]
  coverages:
    type: array
    description: tip study, percent of the beam length from the tip
    items: {type: number, exclusiveMinimum: 0, maximum: 100}
    default: [10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100]
  x_mid:
    type: array
    description: length study, electrode centres, m
    items: {type: number}
    default: [0.17, 0.20, 0.22, 0.25, 0.27, 0.30, 0.32, 0.35, 0.37, 0.40, 0.42, 0.45, 0.47, 0.50, 0.52, 0.55, 0.57, 0.60, 0.62, 0.65]
  electrode_length:
    type: number
    exclusiveMinimum: 0
    description: length study, electrode length, m
    default: 0.1
  confirm:
    type: array
    description: >-
      one-way scenes: conditions whose ACC-chosen and best one-way ranges are re-run
      two-way (warm start from the condition's limit cycle); [] for none
    items: {type: string}
    default: []
  two_way_search:
    type: object
    additionalProperties: false
    description: >-
      the two-way power optimum (rule two_way_search, acc.two_way_search): range and load
      searched on coupled runs, each warm-started from the nearest finished run; the
      budget's fields default to acc.two_way_search.SearchBudget's
    properties:
      conditions:
        type: array
        description: coupled conditions whose two-way optimum is searched; [] for none
        items: {type: string}
        uniqueItems: true
        default: []
      runs: {type: integer, minimum: 1, description: coupled runs a condition, at most}
      candidates: {type: integer, minimum: 1, description: ranges of the one-way short list}
      separation: {type: number, exclusiveMinimum: 0, description: "m, between short-listed ranges (one end)"}
      load_runs: {type: integer, minimum: 1, description: runs of the load step (Brent in log R)}
      load_span: {type: number, exclusiveMinimum: 1, description: "the load step's interval: the one-way best load times or over this"}
      load_rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: the load step's tolerance on R}
      steps:
        type: array
        description: m, the range step's moves of x1 and x2, in turn
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
      load_factors:
        type: array
        description: the load's moves beside each range step (one factor > 1 a step)
        items: {type: number, exclusiveMinimum: 1}
        minItems: 1
      min_length: {type: number, exclusiveMinimum: 0, description: "m, the shortest range a move may make"}
      segment_runs: {type: integer, minimum: 0, description: "runs of the one-way best 3-segment design on its own loads, two-way (every load scaled by one factor, Brent in log); 0: none"}
      wired_runs: {type: integer, minimum: 0, description: "runs of the one-way best single-load wiring (series or parallel, 3 segments on one load), two-way (its load scaled by one factor, Brent in log); 0: none"}
    default: {}
  levels:
    type: object
    description: >-
      condition -> its accuracy level (a key of accuracy_levels) instead of `accuracy`:
      one study over several levels (config/accuracy.yaml)
    additionalProperties: {type: string}
    default: {}
  warm_start_from:
    type: object
    description: >-
      condition -> another condition whose limit cycle its full-coverage run starts from
      (a warm start across flow conditions: the flag then needs less time to settle);
      conditions not named start from rest
    additionalProperties: {type: string}
    default: {}
  time_step_scale:
    type: object
    description: >-
      condition -> factor on its accuracy level's fluid.dt: a condition whose flag
      flutters more slowly keeps the level's steps a period with a longer step; conditions
      not named take the level's fluid.dt
    additionalProperties: {type: number, exclusiveMinimum: 0}
    default: {}
  warm_periods:
    type: number
    exclusiveMinimum: 0
    description: >-
      a warm-started range runs until its voltage settles (time.settle), at most this
      many limit-cycle periods
    default: 12
  designs:
    type: object
    additionalProperties: false
    description: the designs beyond the paper's question (rule designs)
    properties:
      prove:
        type: boolean
        description: >-
          prove each wired (parallel, series) segmented design optimal on the station
          grid within prove_rtol (acc.parallel_proof, acc.series_proof), and put the
          proven bound in the design table instead of the search's; minutes a
          condition and wiring, so off by default
        default: false
      prove_rtol:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 0.1
        description: the share the proven bound may lie above the design
        default: 2.0e-3
    default: {}
required: [name, scene, accuracy, accuracy_levels, conditions, studies]
