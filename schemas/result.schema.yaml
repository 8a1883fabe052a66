$schema: "https://json-schema.org/draft/2020-12/schema"
$id: result.schema.yaml
title: A pipegrasp result (result.json)
description: >-
  The grasp chosen for one order, its costs and the robot configuration at every waypoint.
  Poses are 4 x 4 homogeneous matrices (rows) in metres, world frame; joints in radians.
type: object
additionalProperties: false
required: [order, status, algorithm, strategy, seed, certified, grasp, cost, constraint_cost,
           waypoints, evaluations, cache_hits, seconds]
$defs:
  matrix4:
    type: array
    minItems: 4
    maxItems: 4
    items: {type: array, minItems: 4, maxItems: 4, items: {type: number}}
  grasp:
    type: object
    additionalProperties: false
    required: [label, section, len_mm, phi_deg, theta_deg]
    properties:
      label: {type: string}
      section: {type: string}
      len_mm: {type: number, minimum: 0}
      phi_deg: {type: number, minimum: -180, exclusiveMaximum: 180}
      theta_deg: {enum: [0, 180]}
  reach:
    description: >-
      How far out of reach an unreachable waypoint is: beyond_reach_mm, how far the point the
      arm's shoulder and elbow must place (OPW: the wrist centre; UR: axis 5's origin, then the
      wrist-1 point) lies outside the annulus they reach, the least over the arm's branches (for
      OPW arms the distance the TCP, its orientation kept, must move); when 0, the joint whose limit the
      nearest branch exceeds and by how much (absent when every branch fits: a single-IK
      waypoint whose numeric IK did not converge).
    type: object
    additionalProperties: false
    required: [beyond_reach_mm]
    properties:
      beyond_reach_mm: {type: number, minimum: 0}
      joint: {type: string}
      beyond_limit_deg: {type: number, minimum: 0}
  cost:
    type: object
    additionalProperties: false
    required: [total, joint_motion, deformation_mm, manipulability, weights]
    properties:
      total: {type: [number, "null"]}
      joint_motion: {type: number}
      deformation_mm: {type: number}
      manipulability: {type: number}
      weights:
        type: object
        additionalProperties: false
        required: [joint_motion, deformation, manipulability]
        properties:
          joint_motion: {type: number}
          deformation: {type: number}
          manipulability: {type: number}
properties:
  order: {type: string}
  order_file:
    description: "the order file as given to the command (relative to its working directory); `pipegrasp export` reads it unless --order is given"
    type: string
  status:
    description: >-
      what is known of the grasp: certified_optimum when the search certified it (the exhaustive
      search of the whole grid, `certified` true), best_found for the best feasible grasp a
      metaheuristic or a single evaluation found, infeasible when no feasible grasp was found
    enum: [certified_optimum, best_found, infeasible]
  algorithm: {enum: [bees, ga, pso, exhaustive, evaluate]}
  strategy: {type: [string, "null"]}
  seed: {type: [integer, "null"]}
  single_ik: {type: boolean}
  certified: {type: boolean}
  grasp: {$ref: "#/$defs/grasp"}
  cost: {$ref: "#/$defs/cost"}
  constraint_cost: {type: integer, minimum: 0}
  grasp_failure:
    description: "why the grasp cannot be held at all (the gripper does not close on its section); absent when it can"
    type: string
  waypoints:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [status, pipe_pose, tcp_pose, ik_solutions, free_solutions]
      properties:
        status: {enum: [ok, unreachable, colliding]}
        contact: {type: string}
        contact_distance_mm:
          description: "the colliding pair's clearance (colliding waypoints; 0 when the bodies intersect)"
          type: number
        reach: {$ref: "#/$defs/reach"}
        ik_solutions: {type: integer, minimum: 0}
        free_solutions: {type: integer, minimum: 0}
        pipe_pose: {$ref: "#/$defs/matrix4"}
        tcp_pose: {$ref: "#/$defs/matrix4"}
        joints_rad: {type: array, minItems: 6, maxItems: 6, items: {type: number}}
        max_deformation_mm: {type: number}
        force_manipulability: {type: number}
  cut_segments: {type: array, items: {type: string}}
  approach:
    description: >-
      The straight approach to waypoint 0 and the retreat from the last waypoint (the order's
      approach settings). not_planned: the grasp has no collision-free path. With checked true a
      failed approach or retreat makes the grasp infeasible (constraint cost + 1).
    type: object
    additionalProperties: false
    required: [checked, distance_mm, status]
    properties:
      checked: {type: boolean}
      distance_mm: {type: number, minimum: 0}
      status: {enum: [ok, failed, not_planned]}
      approach_ok: {type: boolean}
      retreat_ok: {type: boolean}
      failure: {type: string}
      approach_samples: {type: integer, minimum: 0}
      retreat_samples: {type: integer, minimum: 0}
      home:
        description: >-
          the joint moves from the robot's home pose to the pre-grasp and from the retreat back
          home (robot file's home_deg; absent without one), checked like the approach. They do
          not count in the search; a failure refuses the programs.
        type: object
        additionalProperties: false
        required: [status]
        properties:
          status: {enum: [ok, failed]}
          failure: {type: string}
  programs:
    description: >-
      What became of the robot programs the order's `export:` asks for (absent when it asks for
      none): written, or refused with the reason. Nothing known to collide is exported: the
      approach and retreat are checked before export even with approach.checked false, and a
      failure refuses every program of the order.
    type: object
    additionalProperties: false
    required: [status]
    properties:
      status: {enum: [written, refused]}
      reason: {type: string}
  evaluations: {type: integer, minimum: 0}
  cache_hits: {type: integer, minimum: 0}
  bounded:
    description: >-
      Grasp requests a cutoff settled without a complete evaluation: a Bees Algorithm recruit or
      a PSO position that could not beat its site or personal best. Their scores are not cached.
    type: integer
    minimum: 0
  input_hash:
    description: >-
      Written by `pipegrasp run` and `batch`: digest of the order file, its evaluation context and the
      optimiser settings; a rerun skips the order while it is unchanged.
    type: string
    pattern: "^[0-9a-f]{32}$"
  seconds: {type: number, minimum: 0}
  iterations: {type: integer, minimum: 0}
  trace:
    description: "best cost after each iteration, for the convergence plot"
    type: array
    items:
      type: object
      additionalProperties: false
      required: [iteration, evaluations, constraint_cost, total]
      properties:
        iteration: {type: integer}
        evaluations: {type: integer}
        constraint_cost: {type: integer}
        total: {type: [number, "null"]}
  exhaustive:
    type: object
    additionalProperties: false
    required: [grid_size, reachable, full_evaluations, near_optimal]
    properties:
      grid_size: {type: integer}
      reachable: {type: integer}
      full_evaluations: {type: integer}
      bounded: {type: integer}
      near_optimal:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [grasp, total]
          properties:
            grasp: {type: string}
            total: {type: number}
      feasible: {type: integer}
      feasible_share: {type: number}
      regions: {type: array, items: {type: integer}}
  pareto:
    description: >-
      Written by `run --algo exhaustive --pareto`: the Pareto front of the whole grid over the
      objectives. A grasp's objective vector is its cost's (joint_motion, deformation_mm,
      manipulability): O1 and O3 along the one path its evaluation chooses (the cheapest
      collision-free path for the weighted sum), O2 of its position. The front holds every
      feasible grasp whose vector no other feasible grasp's dominates (no worse in every
      objective, better in one; equal vectors are all kept), lowest total first. Reachable
      grasps are either evaluated or skipped, because a front member dominated their
      per-objective lower bounds.
    type: object
    additionalProperties: false
    required: [reachable, evaluated, feasible, skipped, front_size, front]
    properties:
      reachable: {type: integer, minimum: 0}
      evaluated: {type: integer, minimum: 0}
      feasible: {type: integer, minimum: 0}
      skipped: {type: integer, minimum: 0}
      front_size: {type: integer, minimum: 0}
      optimum_on_front:
        description: "whether the weighted optimum (`grasp`) is a point of the front; absent without a feasible grasp"
        type: boolean
      optimum_dominated_by:
        description: "when it is not: the first front member that dominates it (often by rounding alone, its θ twin)"
        type: string
      front:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [grasp, total, joint_motion, deformation_mm, manipulability]
          properties:
            grasp: {type: string}
            total: {type: number}
            joint_motion: {type: number}
            deformation_mm: {type: number}
            manipulability: {type: number}
  blocking:
    description: >-
      What blocks the order (an infeasible order, or any with `run --survey`): why the grasps the
      search evaluated in full failed, each grasp counted once per cause, shares of `grasps`.
      A colliding waypoint's pair is the first failing pair of its first IK solution.
    type: object
    additionalProperties: false
    required: [grasps, infeasible, waypoints, segments_cut, pairs, pairs_total, gripper_cannot_hold,
               approach_failed, nearest_miss]
    properties:
      grasps: {description: "grasps evaluated in full (sent without a cutoff, or all with --survey)", type: integer}
      infeasible: {type: integer}
      waypoints:
        description: "every waypoint: the grasps it made unreachable (no IK solution) or colliding (every solution collides)"
        type: array
        items:
          type: object
          additionalProperties: false
          required: [waypoint, unreachable, unreachable_share, colliding, colliding_share]
          properties:
            waypoint: {type: integer}
            unreachable: {type: integer}
            unreachable_share: {type: number}
            colliding: {type: integer}
            colliding_share: {type: number}
      segments_cut:
        description: "the segments some grasp had cut (every remaining path collides there), with their counts"
        type: array
        items:
          type: object
          additionalProperties: false
          required: [segment, grasps, share]
          properties:
            segment: {type: string}
            grasps: {type: integer}
            share: {type: number}
      pairs:
        description: "the ten pairs that block most grasps (then most waypoints, then by name)"
        type: array
        items:
          type: object
          additionalProperties: false
          required: [pair, grasps, share, waypoints]
          properties:
            pair: {type: string}
            grasps: {description: "grasps in which it blocked at least one waypoint", type: integer}
            share: {type: number}
            waypoints: {description: "(grasp, waypoint) occurrences", type: integer}
      pairs_total: {description: "how many distinct pairs blocked some waypoint", type: integer}
      gripper_cannot_hold: {description: "grasps on a section the gripper cannot close on", type: integer}
      approach_failed: {type: integer}
      nearest_miss:
        description: "the best infeasible grasp by Deb's rules (ties: the lower grid index) and its violations; null when none was infeasible"
        type: [object, "null"]
        additionalProperties: false
        required: [grasp, constraint_cost, violations]
        properties:
          grasp: {type: string}
          constraint_cost: {type: integer}
          violations:
            type: array
            items:
              type: object
              additionalProperties: false
              required: [kind]
              properties:
                kind: {enum: [grasp, unreachable, colliding, cut_segment, approach]}
                waypoint: {type: integer}
                reach: {$ref: "#/$defs/reach"}
                pair: {type: string}
                distance_mm: {type: number}
                what: {type: string}
