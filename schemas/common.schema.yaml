$schema: "https://json-schema.org/draft/2020-12/schema"
$id: common.schema.yaml
title: Definitions shared by the pipegrasp file formats
$defs:
  name:
    description: "a name of letters, digits, '_', '.' or '-' (at most 64 characters)"
    type: string
    pattern: "^[A-Za-z0-9_.-]{1,64}$"
  file_name:
    description: "a safe file name: a letter or digit, then letters, digits, '_', '.' or '-' (at most 64 characters)"
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$"
  file_reference:
    description: "a path relative to this file, inside the allowed directory tree"
    type: string
    minLength: 1
    maxLength: 1024
  point_mm:
    description: "[x, y, z] in millimetres"
    type: array
    items: {type: number}
    minItems: 3
    maxItems: 3
  positive_length_mm:
    type: number
    exclusiveMinimum: 0
    maximum: 100000
  pose:
    description: "a pose: position_mm and one of rpy_deg or quaternion_wxyz"
    type: object
    additionalProperties: false
    required: [position_mm]
    properties:
      position_mm: {$ref: "#/$defs/point_mm"}
      rpy_deg:
        description: "[roll, pitch, yaw] in degrees, R = Rz(yaw) Ry(pitch) Rx(roll)"
        type: array
        items: {type: number}
        minItems: 3
        maxItems: 3
      quaternion_wxyz:
        description: "a unit quaternion [w, x, y, z]"
        type: array
        items: {type: number}
        minItems: 4
        maxItems: 4
    oneOf:
      - {description: "rpy_deg", required: [rpy_deg]}
      - {description: "quaternion_wxyz", required: [quaternion_wxyz]}
