-- Fish (the paper's water examples). Size follows the cluster radius, the heading follows
-- the velocity but turns at a limited rate, and the swim cycle runs faster when the
-- cluster moves faster. Nothing pops: a fish grows in over the frames before its cluster
-- is born (swimming in along its path) and shrinks away after it ends; a fish born from a
-- split starts on its parent, with its heading and size, fades in and swims apart; a fish
-- whose cluster merges swims into the receiver as it shrinks.
-- Brush clip used: swim.

local BRUSH = "fish"
local RADIUS = brush_radius(BRUSH)
local SWIM_SECONDS = clip_seconds(BRUSH, "swim")
local TURN_STEP = 3.0 / fps      -- radians the heading may turn per frame (3 rad/s)
local COS_TURN_STEP = math.cos(TURN_STEP)
local GROW = 4                   -- frames a fish grows in before its cluster's birth
local SHRINK = 6                 -- frames it shrinks away after its cluster's death
local SPLIT_FRAMES = 6           -- frames a split child takes to leave its parent
local BEATS_PER_LENGTH = 0.5     -- swim cycles per body length travelled
local WORLD_UP = vec3(0, 1, 0)
local FORWARD = vec3(1, 0, 0)
-- One options table, updated in place each frame (this file runs afresh for every
-- cluster, so nothing is shared between fish).
local SWIM = {loop = true, speed = 0, offset = 0}

head = GROW
tail = SHRINK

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

  -- Where the fish wants to head: along its motion, or its parent's while on it.
  local target = speed > 1e-6 and cluster.velocity / speed or nil
  if parent and apart < 1 and parent.speed > 1e-6 then target = normalize(parent.velocity) end
  local heading = state.heading
  if not heading then
    heading = target or FORWARD                       -- first frame: face the motion
  elseif target then
    heading = turn(heading, target)
  end
  state.heading = heading

  -- Where it is: on its path (continued before birth and after death), on its parent
  -- after a split, into the receiver after a merge.
  local position = cluster.moving_center
  local size = radius
  if parent then
    position = lerp(parent.center, position, apart)
    size = lerp(parent.steady_radius, radius, apart)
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
end
