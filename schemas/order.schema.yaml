$schema: "https://json-schema.org/draft/2020-12/schema"
$id: order.schema.yaml
title: A pipegrasp order
description: >-
  One pipe assembly to be carried along a trajectory by one robot in one cell. Lengths are in
  millimetres and angles in degrees wherever a field name says so; poses are in the world frame.
type: object
additionalProperties: false
required: [id, robot, cell, pipe, trajectory]
properties:
  id:
    $ref: "common.schema.yaml#/$defs/file_name"
  description:
    type: string
    maxLength: 4096
  robot:
    $ref: "common.schema.yaml#/$defs/file_reference"
  cell:
    $ref: "common.schema.yaml#/$defs/file_reference"
  pipe:
    type: object
    additionalProperties: false
    required: [materials, nodes, sections]
    properties:
      materials:
        type: array
        minItems: 1
        maxItems: 64
        items:
          type: object
          additionalProperties: false
          required: [name, density_kg_m3, youngs_modulus_gpa, shear_modulus_gpa]
          properties:
            name: {$ref: "common.schema.yaml#/$defs/name"}
            density_kg_m3: {type: number, exclusiveMinimum: 0, maximum: 100000}
            youngs_modulus_gpa: {type: number, exclusiveMinimum: 0, maximum: 10000}
            shear_modulus_gpa: {type: number, exclusiveMinimum: 0, maximum: 10000}
      nodes:
        type: array
        minItems: 2
        maxItems: 1000
        items:
          type: object
          additionalProperties: false
          required: [id, xyz_mm]
          properties:
            id: {$ref: "common.schema.yaml#/$defs/name"}
            xyz_mm: {$ref: "common.schema.yaml#/$defs/point_mm"}
      sections:
        type: array
        minItems: 1
        maxItems: 1000
        items:
          type: object
          additionalProperties: false
          required: [id, from, to, od_mm, id_mm, material]
          properties:
            id: {$ref: "common.schema.yaml#/$defs/name"}
            from: {$ref: "common.schema.yaml#/$defs/name"}
            to: {$ref: "common.schema.yaml#/$defs/name"}
            od_mm: {$ref: "common.schema.yaml#/$defs/positive_length_mm"}
            id_mm: {$ref: "common.schema.yaml#/$defs/positive_length_mm"}
            material: {$ref: "common.schema.yaml#/$defs/name"}
  trajectory:
    description: "the pipe poses A_p,0 ... A_p,n in the world frame; A_p,0 rests on the fixture"
    type: array
    minItems: 2
    maxItems: 10000
    items: {$ref: "common.schema.yaml#/$defs/pose"}
  grid:
    type: object
    additionalProperties: false
    default: {}
    properties:
      len_step_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 1}
      phi_step_deg: {type: number, exclusiveMinimum: 0, maximum: 360, default: 1}
  objective:
    description: "the weights of joint motion (O1), deformation (O2) and manipulability (O3)"
    type: object
    additionalProperties: false
    default:
      ahp: [[1, 6, 2], ["1/6", 1, "1/4"], ["1/2", 4, 1]]
    properties:
      weights:
        type: object
        additionalProperties: false
        required: [joint_motion, deformation, manipulability]
        properties:
          joint_motion: {type: number, minimum: 0, maximum: 1000000}
          deformation: {type: number, minimum: 0, maximum: 1000000}
          manipulability: {type: number, minimum: 0, maximum: 1000000}
      ahp:
        description: "a 3 x 3 pairwise comparison matrix (O1, O2, O3); entries are numbers or fractions such as \"1/6\""
        type: array
        minItems: 3
        maxItems: 3
        items:
          type: array
          minItems: 3
          maxItems: 3
          items:
            anyOf:
              - {description: "a positive number", type: number, exclusiveMinimum: 0}
              - {description: "a fraction such as \"1/6\"", type: string, pattern: "^[0-9]+(\\.[0-9]+)?/[0-9]+(\\.[0-9]+)?$"}
    oneOf:
      - {description: "weights", required: [weights]}
      - {description: "ahp", required: [ahp]}
  optimiser:
    type: object
    additionalProperties: false
    default: {}
    properties:
      algorithm: {enum: [bees, ga, pso, exhaustive], default: bees}
      strategy: {enum: [str1, str2, str3, str4], default: str3}
      seed: {type: integer, minimum: 0, maximum: 4294967295, default: 1}
      max_iterations: {type: integer, minimum: 1, maximum: 100000, default: 45}
      target_cost:
        description: "stop once the best cost is within 0.1% of this value"
        type: number
        exclusiveMinimum: 0
      bees:
        type: object
        additionalProperties: false
        default: {}
        properties:
          ns: {type: integer, minimum: 1, maximum: 100000, default: 34}
          ne: {type: integer, minimum: 0, maximum: 100000, default: 1}
          nb: {type: integer, minimum: 0, maximum: 100000, default: 4}
          nre: {type: integer, minimum: 0, maximum: 100000, default: 10}
          nrb: {type: integer, minimum: 0, maximum: 100000, default: 3}
          stlim: {type: integer, minimum: 1, maximum: 100000, default: 10}
          neighbourhood: {description: "initial neighbourhood as a proportion of each variable's range", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.2}
          shrink: {description: "factor applied to a neighbourhood that did not improve", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.7}
      ga:
        type: object
        additionalProperties: false
        default: {}
        properties:
          population: {type: integer, minimum: 2, maximum: 100000, default: 34}
          mutation_rate: {type: number, minimum: 0, maximum: 1, default: 0.2}
      pso:
        type: object
        additionalProperties: false
        default: {}
        properties:
          population: {type: integer, minimum: 2, maximum: 100000, default: 34}
          connectivity: {description: "share of the swarm each particle sees", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1}
  collision:
    type: object
    additionalProperties: false
    default: {}
    properties:
      safety_distance_mm: {type: number, minimum: 0, maximum: 1000, default: 10}
      max_joint_step_deg: {description: "largest joint move between states checked along a segment", type: number, exclusiveMinimum: 0, maximum: 90, default: 1}
  fea:
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_element_mm: {type: number, exclusiveMinimum: 0, maximum: 10000, default: 25}
      shear: {description: "add the tubes' shear deformation (Timoshenko beams)", type: boolean, default: false}
  approach:
    type: object
    additionalProperties: false
    default: {}
    properties:
      distance_mm: {description: "pre-grasp retraction along the approach axis", type: number, minimum: 0, maximum: 2000, default: 100}
      checked: {type: boolean, default: true}
  carriage:
    description: >-
      How the rail's carriage moves during the job, for a cell with a rail (cell.schema.yaml's
      rail). Locked: it stands at locked_mm from grasp to home, a static obstacle there. Free:
      each waypoint's carriage position is chosen together with the arm's configuration, from
      the positions step_mm apart along the travel (multiples of step_mm, 0 among them).
    type: object
    additionalProperties: false
    default: {locked_mm: 0}
    properties:
      locked_mm: {type: number, minimum: -100000, maximum: 100000}
      free:
        type: object
        additionalProperties: false
        default: {}
        properties:
          step_mm: {description: "spacing of the carriage positions searched", type: number, minimum: 5, maximum: 10000, default: 200}
          metres_per_radian: {description: "carriage travel that counts as one radian of joint motion in O1", type: number, exclusiveMinimum: 0, maximum: 100, default: 1}
          max_step_mm: {description: "the largest carriage motion between the states checked along a segment", type: number, exclusiveMinimum: 0, maximum: 1000, default: 10}
    oneOf:
      - {description: "locked", required: [locked_mm]}
      - {description: "free", required: [free]}
  export:
    type: array
    maxItems: 16
    default: []
    items: {enum: [urscript, krl, rapid, ros, ros1, csv, report]}
