type: object
description: "report stage settings: results/summary.md and the HTML report"
additionalProperties: false
default: {}
properties:
  published_file:
    type: string
    description: "published / measured reference values compared in results/summary.md (path, relative to the repo root)"
    default: "data/published_results.yaml"
