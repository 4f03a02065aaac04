-- Fish (the paper's water examples). Size follows the cluster radius, the heading follows
-- the velocity but turns at a limited rate, and the swim cycle runs faster when the
-- cluster moves faster. Nothing pops: a fish grows in over the frames before its cluster
-- is born (swimming in along its path) and shrinks away after it ends; a fish born from a
-- split starts on its parent, with its heading and size, fades in and swims apart; a fish
-- whose cluster merges swims into the receiver as it shrinks.
-- The body bends into its turns: the heading's turn rate times the swim rate sets a bend
-- (deformer `bend`) in the horizontal plane of the fish (`bend_axis` π/2).
-- Brush clip used: swim; params bend, bend_axis.

local BRUSH = "fish"
local RADIUS = brush_radius(BRUSH)
local SWIM_SECONDS = clip_seconds(BRUSH, "swim")
local TURN_STEP = 3.0 / fps      -- radians the heading may turn per frame (3 rad/s)
local COS_TURN_STEP = math.cos(TURN_STEP)
local GROW = 4                   -- frames a fish grows in before its cluster's birth
local SHRINK = 6                 -- frames it shrinks away after its cluster's death
local SPLIT_FRAMES = 6           -- frames a split child takes to leave its parent
local BEATS_PER_LENGTH = 0.5     -- swim cycles per body length travelled
-- Schooling (the classic separation and alignment rules) over the clusters around this one:
-- a fish moves half the overlap away from each neighbour closer than the sum of their radii
-- (at most KEEP_OUT radii), then shrinks to its share of the distance left between it and
-- each neighbour after both moved. Every fish computes its neighbours' moves the same way
-- from the same centres, so two fish never overlap once their pair is established; a pair's
-- push and shrink build up over RAMP frames after the younger one's birth and ease off
-- before the first leaves. It also turns a little towards its neighbours' mean heading.
-- params.schooling = false switches it off.
local SCHOOLING = params.schooling ~= false
local KEEP_OUT = 0.6             -- largest push, in the fish's radii
local ALIGNMENT = 0.35           -- weight of the neighbours' mean heading
local RAMP = 4                   -- frames a pair's push and shrink take to build up or ease off
local BEND_PER_TURN = 0.3        -- body bend (radians) per rad/s of turning per unit of swim rate
local MAX_BEND = 0.8             -- largest body bend (radians)
local SIDEWAYS = math.pi / 2     -- bend_axis: the brush's up turned a quarter turn, forward × up
local WORLD_UP = vec3(0, 1, 0)
local FORWARD = vec3(1, 0, 0)
-- One options table, updated in place each frame (this file runs afresh for every
-- cluster, so nothing is shared between fish).
local SWIM = {loop = true, speed = 0, offset = 0}

head = GROW
tail = SHRINK

-- How much of a pair's push and shrink applies at this frame (0 → 1 over RAMP frames after
-- the younger's birth, back to 0 before the first of them starts to leave).
local function pair_weight(a, b)
  local start = math.max(a.birth, b.birth)
  local stop = math.min(a.fade_start, b.fade_start) - 1
  return clamp(math.min(a.frame - start + 1, stop - a.frame + 1) / RAMP, 0, 1)
end

-- The neighbours of view v that overlap it or could after both moved (closer than
-- (1 + KEEP_OUT) times the sum of their radii), each with its weight and direction away.
local function overlapping(v)
  local r, c, found = v.steady_radius, v.moving_center, {}
  for _, n in ipairs(v:neighbours(4 * r)) do
    local reach = r + n.steady_radius
    local d = distance(c, n.moving_center)
    if d < (1 + KEEP_OUT) * reach then
      found[#found + 1] = {view = n, d = d, reach = reach, w = pair_weight(v, n),
                           away = d > 1e-9 and (c - n.moving_center) / d or vec3(1, 0, 0)}
    end
  end
  return found
end

-- The move of view v away from the neighbours it overlaps (at most KEEP_OUT radii).
local function push_of(v, close)
  local r, push = v.steady_radius, vec3(0, 0, 0)
  for _, n in ipairs(close) do
    if n.d < n.reach then
      local step = math.min(0.5 * (n.reach - n.d), KEEP_OUT * math.min(r, n.view.steady_radius))
      push = push + n.away * (step * n.w)
    end
  end
  local len = length(push)
  if len > KEEP_OUT * r then push = push * (KEEP_OUT * r / len) end
  return push
end

-- This fish's move, the size its neighbours leave it after they moved too, and their mean
-- direction of motion (nil without neighbours), from where the clusters are at this frame
-- (moving_center: in a grace sample the centre carries on along the velocity).
local function school(cluster, radius)
  local close = overlapping(cluster)
  local push, room = push_of(cluster, close), radius
  local here = cluster.moving_center + push
  for _, n in ipairs(close) do
    local there = n.view.moving_center + push_of(n.view, overlapping(n.view))
    local share = distance(here, there) * radius / n.reach
    room = math.min(room, lerp(radius, math.min(radius, share), n.w))
  end
  local heading = vec3(0, 0, 0)
  for _, n in ipairs(cluster:neighbours(6 * radius)) do
    if n.speed > 1e-6 and distance(cluster.center, n.center) < 1.5 * (radius + n.steady_radius) then
      heading = heading + n.velocity / n.speed
    end
  end
  return push, room, length(heading) > 1e-6 and normalize(heading) or nil
end

-- Turns heading h towards direction d by at most TURN_STEP.
local function turn(h, d)
  if dot(h, d) >= COS_TURN_STEP then return d end
  local axis = cross(h, d)
  if length(axis) < 1e-9 then axis = WORLD_UP end   -- exactly opposite: turn about up
  return normalize(quat.axis_angle(axis, TURN_STEP) * h)
end

function shade(cluster, stamp)
  stamp.brush = BRUSH
  local state = stamp.state
  local speed = cluster.speed
  local parent = cluster.split_from                  -- the parent at this frame, or nil
  local apart = separation(cluster, SPLIT_FRAMES)    -- 0 on the parent, 1 on its own

  -- Size: the radius of the cluster's last full sample (held through a dip in grace).
  local radius = cluster.steady_radius

  -- Its school: its move away from its neighbours, the room they leave, their heading.
  local push, room, along = vec3(0, 0, 0), radius, nil
  if SCHOOLING and cluster.alive then push, room, along = school(cluster, radius) end

  -- Where the fish wants to head: along its motion (and its school's), or its parent's
  -- while on it.
  local target = speed > 1e-6 and cluster.velocity / speed or nil
  if target and along then target = normalize(target + along * ALIGNMENT) end
  if parent and apart < 1 and parent.speed > 1e-6 then target = normalize(parent.velocity) end
  local heading = state.heading
  local previous = heading
  if not heading then
    heading = target or FORWARD                       -- first frame: face the motion
  elseif target then
    heading = turn(heading, target)
  end
  state.heading = heading
  -- Turn rate about world up (rad/s, positive: turning left seen from above).
  local turn_rate = previous and clamp(dot(cross(previous, heading), WORLD_UP), -1, 1) * fps or 0

  -- Where it is: on its path (continued before birth and after death), on its parent
  -- after a split, into the receiver after a merge.
  local position = cluster.moving_center + push
  local size = room
  if parent then
    position = lerp(parent.center, position, apart)
    size = lerp(parent.steady_radius, room, apart)
  end
  local into = cluster.merge_into
  if into then position = lerp(position, into.center, merging(cluster, SHRINK)) end

  local present = presence(cluster, GROW, SHRINK)
  stamp.position = position
  stamp:orient(heading, WORLD_UP)
  if parent and cluster.frames_to_birth > 0 then
    stamp.scale = size / RADIUS                       -- on its parent: fade in at its size
    stamp.opacity = present
  else
    stamp.scale = present * size / RADIUS
  end

  -- Swim phase integrated over frames, so a change of speed never makes the tail jump.
  local rate = clamp(speed / (2 * size) * BEATS_PER_LENGTH * SWIM_SECONDS, 0.5, 3.0)
  local phase = (state.phase or rand(cluster.id, 1) * SWIM_SECONDS) + rate / fps
  state.phase = phase
  SWIM.offset = phase
  stamp:play("swim", SWIM)

  -- Bend into the turn (the inside of a left turn is −(heading × up), the bend direction's
  -- opposite), eased over a couple of frames so the body does not snap.
  local bend = clamp(-BEND_PER_TURN * turn_rate * rate, -MAX_BEND, MAX_BEND)
  bend = lerp(state.bend or 0, bend, 0.5)
  state.bend = bend
  stamp.params = {bend = bend, bend_axis = SIDEWAYS}
end
