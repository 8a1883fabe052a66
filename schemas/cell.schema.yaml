$schema: "https://json-schema.org/draft/2020-12/schema"
$id: cell.schema.yaml
title: A pipegrasp cell
description: >-
  The static environment of a robot cell: named obstacles with poses in the world frame (z up),
  the fixture the pipe rests on at the first waypoint, where the robot is mounted, and the
  obstacle pairs that may touch.
type: object
additionalProperties: false
required: [id, obstacles, fixture, robot_mount]
properties:
  id: {$ref: "common.schema.yaml#/$defs/file_name"}
  description: {type: string, maxLength: 4096}
  obstacles:
    type: array
    minItems: 1
    maxItems: 10000
    items:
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
              description: "[x, y, z] edge lengths in millimetres, centred on the pose"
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
            length_mm: {description: "along the pose's z axis, centred on the pose", $ref: "common.schema.yaml#/$defs/positive_length_mm"}
        sphere:
          type: object
          additionalProperties: false
          required: [radius_mm]
          properties:
            radius_mm: {$ref: "common.schema.yaml#/$defs/positive_length_mm"}
        mesh:
          type: object
          additionalProperties: false
          required: [file]
          properties:
            file: {$ref: "common.schema.yaml#/$defs/file_reference"}
            scale: {description: "factor from the mesh file's units to metres", type: number, exclusiveMinimum: 0, maximum: 1000, default: 0.001}
      oneOf:
        - {description: "box", required: [box]}
        - {description: "cylinder", required: [cylinder]}
        - {description: "sphere", required: [sphere]}
        - {description: "mesh", required: [mesh]}
  fixture:
    description: "names of the obstacles the pipe rests on at waypoint 0 (allowed to touch the pipe there only)"
    type: array
    minItems: 1
    maxItems: 64
    items: {$ref: "common.schema.yaml#/$defs/name"}
  robot_mount:
    description: "world pose of the robot's mounting plate (on the overhead rail's carriage); the robot file's mounting pose follows it"
    $ref: "common.schema.yaml#/$defs/pose"
  rail:
    description: >-
      A linear external axis the robot's mounting plate travels on (an overhead rail's carriage):
      robot_mount is the plate's pose with the carriage at position 0, and at position s it is
      moved by s along `direction`. An order locks the carriage at a position or leaves it free
      (order.schema.yaml's carriage).
    type: object
    additionalProperties: false
    required: [direction, travel_mm, max_speed_mm_s, max_acceleration_mm_s2, carriage]
    properties:
      name: {description: "the axis' joint name in ROS trajectories", $ref: "common.schema.yaml#/$defs/name", default: rail}
      direction:
        description: "direction of travel in the world frame, normalised on reading (not zero)"
        type: array
        items: {type: number, minimum: -1000, maximum: 1000}
        minItems: 3
        maxItems: 3
      travel_mm:
        description: "[lowest, highest] carriage position in millimetres; 0 (robot_mount) lies within"
        type: array
        items: {type: number, minimum: -100000, maximum: 100000}
        minItems: 2
        maxItems: 2
      max_speed_mm_s: {type: number, exclusiveMinimum: 0, maximum: 100000}
      max_acceleration_mm_s2: {type: number, exclusiveMinimum: 0, maximum: 1000000}
      carriage:
        description: >-
          the carriage's collision shapes, poses in the mounting plate's frame; with a locked
          carriage they are obstacles at its position, with a free one they travel with the robot
        type: array
        minItems: 1
        maxItems: 64
        items:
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
  allowed_collisions:
    description: "pairs of names (obstacles, robot links, gripper parts) never checked against each other"
    type: array
    maxItems: 10000
    default: []
    items:
      type: array
      minItems: 2
      maxItems: 2
      items: {$ref: "common.schema.yaml#/$defs/name"}
