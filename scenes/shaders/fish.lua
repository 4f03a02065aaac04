-- Fish (the paper's water examples). Size follows the cluster radius, the heading follows
-- the velocity but turns at a limited rate, and the swim cycle runs faster when the
-- cluster moves faster. A fish born from a split swims along its parent's heading for a
-- few frames before taking its own, so fish visibly split instead of popping in.
-- Brush clip used: swim.

local BRUSH = "fish"
local RADIUS = brush_radius(BRUSH)
local SWIM_SECONDS = clip_seconds(BRUSH, "swim")
local TURN_STEP = 3.0 / fps      -- radians the heading may turn per frame (3 rad/s)
local COS_TURN_STEP = math.cos(TURN_STEP)
local SPLIT_FRAMES = 6           -- frames a split child keeps its parent's heading
local BEATS_PER_LENGTH = 0.5     -- swim cycles per body length travelled
local WORLD_UP = vec3(0, 1, 0)
local FORWARD = vec3(1, 0, 0)
-- One options table, updated in place each frame (this file runs afresh for every
-- cluster, so nothing is shared between fish).
local SWIM = {loop = true, speed = 0, offset = 0}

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
  local speed, radius = cluster.speed, cluster.radius

  -- Where the fish wants to head: along its motion, or its parent's just after a split.
  local target = speed > 1e-6 and cluster.velocity / speed or nil
  if cluster.age < SPLIT_FRAMES then
    local parent = cluster.split_from
    if parent and parent.speed > 1e-6 then target = normalize(parent.velocity) end
  end
  local heading = state.heading
  if not heading then
    heading = target or FORWARD                       -- first frame: face the motion
  elseif target then
    heading = turn(heading, target)
  end
  state.heading = heading

  stamp.position = cluster.center
  stamp.scale = radius / RADIUS
  stamp:orient(heading, WORLD_UP)

  -- Swim phase integrated over frames, so a change of speed never makes the tail jump.
  local rate = clamp(speed / (2 * radius) * BEATS_PER_LENGTH * SWIM_SECONDS, 0.5, 3.0)
  local phase = (state.phase or rand(cluster.id, 1) * SWIM_SECONDS) + rate / fps
  state.phase = phase
  SWIM.offset = phase
  stamp:play("swim", SWIM)
end
