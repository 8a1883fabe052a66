$schema: "https://json-schema.org/draft/2020-12/schema"
$id: robot.schema.yaml
title: A pipegrasp robot
description: >-
  A 6-axis arm with a two-finger gripper: the URDF that gives its chain, joint limits, velocity
  limits and link collision geometry; where it is mounted; the flange-to-TCP transform and the
  gripper's collision shapes; the analytic IK model that must reproduce the URDF chain; and the
  controller's joint conventions for the exporters. Lengths in millimetres and angles in degrees
  wherever a field name says so.
type: object
additionalProperties: false
required: [name, urdf, base_link, tip_link, mounting, flange_to_tcp, gripper, ik, controller]
properties:
  name: {$ref: "common.schema.yaml#/$defs/name"}
  description: {type: string, maxLength: 4096}
  urdf:
    description: "the URDF file, relative to this file"
    $ref: "common.schema.yaml#/$defs/file_reference"
  base_link:
    description: "the URDF link the chain starts at (the analytic model's base frame)"
    type: string
    minLength: 1
    maxLength: 256
  tip_link:
    description: "the URDF link the chain ends at: the flange, z out of it (the analytic model's end frame)"
    type: string
    minLength: 1
    maxLength: 256
  mounting:
    description: >-
      the base link's pose relative to the cell's robot mount (the rail carriage plate); an
      overhead robot hangs with its base turned 180 degrees about x
    $ref: "common.schema.yaml#/$defs/pose"
  home_deg:
    description: >-
      the home pose: the arm's six URDF joint values (degrees) where every job starts and ends.
      The programs move home → pre-grasp first and retreat → home last, and both moves are
      checked against the cell like the approach. Without it a program starts at the
      pre-grasp pose, from wherever the robot stands, and ends where the retreat ends.
    type: array
    items: {type: number, minimum: -1080, maximum: 1080}
    minItems: 6
    maxItems: 6
  flange_to_tcp:
    description: "the TCP in the tip link frame: z the approach, y the direction the fingers close"
    $ref: "common.schema.yaml#/$defs/pose"
  gripper:
    type: object
    additionalProperties: false
    required: [collision]
    properties:
      description: {type: string, maxLength: 4096}
      mass_kg:
        description: >-
          the gripper's mass with its fingers and adapter plate, for the controllers' tool load
          data (RAPID tooldata, KRL $LOAD, URScript set_payload); without it the programs declare
          a massless gripper, which a controller that supervises its loads will not accept
        type: number
        minimum: 0
        maximum: 1000
        default: 0
      cog_mm:
        description: "the gripper's centre of gravity in the tip link (flange) frame"
        type: array
        items: {$ref: "#/$defs/length_mm"}
        minItems: 3
        maxItems: 3
        default: [0, 0, 0]
      pipe_od_mm:
        description: >-
          the outer diameters the fingers can close on, from fully closed to the jaws' stroke; a
          grasp on a section outside it is infeasible. Without it every section is taken to fit.
        type: object
        additionalProperties: false
        required: [min, max]
        properties:
          min: {type: number, minimum: 0, maximum: 10000}
          max: {$ref: "common.schema.yaml#/$defs/positive_length_mm"}
      collision:
        description: "the gripper's collision shapes, poses in the tip link (flange) frame"
        type: array
        minItems: 1
        maxItems: 64
        items: {$ref: "#/$defs/primitive"}
  self_collision:
    description: >-
      the pairs of robot bodies never checked against each other, each with the reason it may be
      left out. Without it, links whose moving joints are adjacent in the chain (the gripper
      counts as part of the last link) and the links behind the three wrist joints are not
      checked against each other.
    type: object
    additionalProperties: false
    required: [disabled]
    properties:
      disabled:
        type: array
        maxItems: 1024
        items:
          type: object
          additionalProperties: false
          required: [links, reason]
          properties:
            links:
              description: "two names: chain links, gripper parts, or 'gripper' for all of its parts"
              type: array
              minItems: 2
              maxItems: 2
              items: {$ref: "common.schema.yaml#/$defs/name"}
            reason:
              description: "why the pair cannot collide or need not be checked"
              type: string
              minLength: 1
              maxLength: 1024
  ik:
    type: object
    additionalProperties: false
    required: [model]
    properties:
      model:
        description: "opw: ortho-parallel arm with spherical wrist; ur: Universal Robots DH chain"
        enum: [opw, ur]
      opw:
        description: "OPW parameters (Brandstoetter et al. 2014); required when model is opw"
        type: object
        additionalProperties: false
        required: [a1_mm, a2_mm, b_mm, c1_mm, c2_mm, c3_mm, c4_mm]
        properties:
          a1_mm: {$ref: "#/$defs/length_mm"}
          a2_mm: {$ref: "#/$defs/length_mm"}
          b_mm: {$ref: "#/$defs/length_mm"}
          c1_mm: {$ref: "#/$defs/length_mm"}
          c2_mm: {$ref: "#/$defs/length_mm"}
          c3_mm: {$ref: "#/$defs/length_mm"}
          c4_mm: {$ref: "#/$defs/length_mm"}
      ur:
        description: "UR standard DH lengths; required when model is ur"
        type: object
        additionalProperties: false
        required: [d1_mm, a2_mm, a3_mm, d4_mm, d5_mm, d6_mm]
        properties:
          d1_mm: {$ref: "#/$defs/length_mm"}
          a2_mm: {$ref: "#/$defs/length_mm"}
          a3_mm: {$ref: "#/$defs/length_mm"}
          d4_mm: {$ref: "#/$defs/length_mm"}
          d5_mm: {$ref: "#/$defs/length_mm"}
          d6_mm: {$ref: "#/$defs/length_mm"}
      joint_signs:
        description: "the model's angle is sign * q - offset, q the URDF joint value"
        type: array
        items: {enum: [-1, 1]}
        minItems: 6
        maxItems: 6
        default: [1, 1, 1, 1, 1, 1]
      joint_offsets_deg:
        type: array
        items: {type: number, minimum: -360, maximum: 360}
        minItems: 6
        maxItems: 6
        default: [0, 0, 0, 0, 0, 0]
  controller:
    description: "controller joint angle = sign * q + offset; used by the exporters only"
    type: object
    additionalProperties: false
    required: [vendor, gripper_output]
    properties:
      vendor: {enum: [abb, kuka, ur]}
      joint_signs:
        type: array
        items: {enum: [-1, 1]}
        minItems: 6
        maxItems: 6
        default: [1, 1, 1, 1, 1, 1]
      joint_offsets_deg:
        type: array
        items: {type: number, minimum: -360, maximum: 360}
        minItems: 6
        maxItems: 6
        default: [0, 0, 0, 0, 0, 0]
      gripper_output:
        description: "the digital output that closes the gripper"
        type: integer
        minimum: 0
        maximum: 4096
      gripper_signal:
        description: >-
          the name of that output in the controller's I/O configuration, which RAPID programs
          address by name (a module whose signals do not exist is not linked); default
          doGripper<gripper_output>. KRL and URScript address the output by its number.
        type: string
        pattern: "^[A-Za-z][A-Za-z0-9_]{0,31}$"
$defs:
  length_mm:
    type: number
    minimum: -100000
    maximum: 100000
  primitive:
    description: "one collision shape: exactly one of box, cylinder (axis along the pose's z) or sphere, centred on its pose"
    type: object
    additionalProperties: false
    required: [name, pose]
    properties:
      name: {$ref: "common.schema.yaml#/$defs/name"}
      pose: {$ref: "common.schema.yaml#/$defs/pose"}
      box:
        type: object
        additionalProperties: false
        required: [size_mm]
        properties:
          size_mm:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 100000}
            minItems: 3
            maxItems: 3
      cylinder:
        type: object
        additionalProperties: false
        required: [radius_mm, length_mm]
        properties:
          radius_mm: {$ref: "common.schema.yaml#/$defs/positive_length_mm"}
          length_mm: {$ref: "common.schema.yaml#/$defs/positive_length_mm"}
      sphere:
        type: object
        additionalProperties: false
        required: [radius_mm]
        properties:
          radius_mm: {$ref: "common.schema.yaml#/$defs/positive_length_mm"}
    oneOf:
      - {description: "box", required: [box]}
      - {description: "cylinder", required: [cylinder]}
      - {description: "sphere", required: [sphere]}
