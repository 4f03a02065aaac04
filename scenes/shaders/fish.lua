-- Fish (the paper's water examples). Size follows the cluster radius, the heading follows
-- the velocity but turns at a limited rate, and the swim cycle runs faster when the
-- cluster moves faster. A fish born from a split swims along its parent's heading for a
-- few frames before taking its own, so fish visibly split instead of popping in.
-- Brush clip used: swim.

local BRUSH = "fish"
local RADIUS = brush_radius(BRUSH)
local SWIM_SECONDS = clip_seconds(BRUSH, "swim")
local TURN_RATE = 3.0       -- radians per second the heading may turn
local SPLIT_FRAMES = 6      -- frames a split child keeps its parent's heading
local BEATS_PER_LENGTH = 0.5  -- swim cycles per body length travelled
local WORLD_UP = vec3(0, 1, 0)
local FORWARD = vec3(1, 0, 0)
local sqrt, acos, min, max = math.sqrt, math.acos, math.min, math.max

-- The direction of v, or nil when it is too short to tell.
local function direction(v)
  local l = length(v)
  if l < 1e-6 then return nil end
  return v / l
end

-- Turns heading h towards d by at most `step` radians.
local function turn(h, d, step)
  local c = max(-1, min(1, dot(h, d)))
  local angle = acos(c)
  if angle <= step then return d end
  local axis = cross(h, d)
  if length(axis) < 1e-9 then axis = WORLD_UP end
  return normalize(quat.axis_angle(axis, step) * h)
end

function shade(cluster, stamp)
  stamp.brush = BRUSH
  local state = stamp.state
  local parent = cluster.split_from
  local target = direction(cluster.velocity)
  if parent and cluster.age < SPLIT_FRAMES then
    target = direction(parent.velocity) or target    -- stay aligned with the parent
  end
  local heading = state.heading
  if not heading then
    heading = target or FORWARD                       -- first frame: face the motion
  elseif target then
    heading = turn(heading, target, TURN_RATE / cluster.fps)
  end
  state.heading = heading

  stamp.position = cluster.center
  stamp.scale = cluster.radius / RADIUS
  stamp:orient(heading, WORLD_UP)

  -- Swim phase integrated over frames, so a change of speed never makes the tail jump.
  local body = 2 * cluster.radius
  local rate = clamp(cluster.speed / body * BEATS_PER_LENGTH * SWIM_SECONDS, 0.5, 3.0)
  local phase = (state.phase or rand(cluster.id, 1) * SWIM_SECONDS) + rate / cluster.fps
  state.phase = phase
  stamp:play("swim", {loop = true, speed = 0, offset = phase})
end
