-- Springs (the paper's procedural example): the spring's axis follows the velocity, it
-- stretches with speed, bends with the curvature of the cluster's path towards its
-- curvature normal, and revolves about its axis at a steady rate. It grows in over the
-- frames before its cluster is born and shrinks away after it ends, so none pops.
--
-- Shape from a small palette, so that springs share posed meshes (the render summary's pose
-- reuse): stretch and bend are held in steps of STEP and move to a new step only when the
-- cluster's value is past the middle of the next one by HYSTERESIS of a step (no flicker
-- between two steps), and a shape is held at least HOLD frames; the revolution is the orientation's turn about the axis, in steps of
-- REV_STEP, with bend_axis turning the bend's plane back by as much, so the bend stays on the
-- curvature normal while the coils revolve (a straight spring is one pose at any angle).

local BRUSH = "spring"
local RADIUS = brush_radius(BRUSH)
local STEP = 3 / 16
local HYSTERESIS = 0.25         -- of a step, beyond the midpoint, before moving to the next
local BASE_STRETCH = 2.0        -- length at rest (a factor of the brush's), up to
local MAX_STRETCH = 1.0         -- this much more at and above FAST
local SLOW, FAST = 4, 36        -- speed in radii per second: no stretch at SLOW, full at FAST
local BEND_GAIN = 0.5           -- bend (radians) per unit of curvature times radius
local MAX_BEND = 1.25
local REV_RATE = 1.5            -- radians per second of revolution
local REV_STEP = math.pi / 4    -- a multiple of bend_axis's step (π/32)
local HOLD = 4                  -- frames a shape is held at least before it moves
local GROW, SHRINK = 4, 4       -- frames of growing in before birth and shrinking after death

head = GROW
tail = SHRINK

-- The palette step nearest `value`, keeping `held` while value stays within its step's
-- reach (half a step plus the hysteresis).
local function held_step(held, value)
  if held and math.abs(value - held) <= STEP * (0.5 + HYSTERESIS) then return held end
  return math.floor(value / STEP + 0.5) * STEP
end

function shade(cluster, stamp)
  stamp.brush = BRUSH
  local state = stamp.state
  local r = cluster.steady_radius                 -- held through a dip in grace
  stamp.position = cluster.moving_center
  stamp.scale = presence(cluster, GROW, SHRINK) * r / RADIUS

  -- The frame: the axis (+Y) along the motion, +X (the bend's direction) on the curvature
  -- normal — the change of velocity across this frame less its part along the motion.
  local v, speed = cluster.velocity, cluster.speed
  local axis = state.axis or vec3(0, 1, 0)
  if speed > 1e-6 then axis = v / speed end
  state.axis = axis
  local dv = cluster:at(cluster.frame + 1).velocity - cluster:at(cluster.frame - 1).velocity
  local n = dv - axis * dot(dv, axis)
  local side = state.side
  if n:length() > 1e-6 then side = n:normalize() end
  if not side or math.abs(dot(side, axis)) > 0.99 then
    side = cross(axis, math.abs(axis.y) < 0.9 and vec3(0, 1, 0) or vec3(1, 0, 0)):normalize()
  end
  side = (side - axis * dot(side, axis)):normalize()
  state.side = side
  -- +Z = +X × +Y in a right-handed frame.
  local frame = quat.from_forward_up(cross(side, axis), axis)

  local rev = math.floor(cluster.age / cluster.fps * REV_RATE / REV_STEP + 0.5) * REV_STEP
  rev = rev % (2 * math.pi)
  stamp.orientation = frame * quat.axis_angle(vec3(0, 1, 0), rev)

  local stretch = BASE_STRETCH + MAX_STRETCH * clamp((speed / r - SLOW) / (FAST - SLOW), 0, 1)
  local bend = clamp(cluster.trajectory_curvature * r * BEND_GAIN, 0, MAX_BEND)
  local since = (state.since or HOLD) + 1
  local s2, b2 = held_step(state.stretch, stretch), held_step(state.bend, bend)
  if state.stretch == nil or ((s2 ~= state.stretch or b2 ~= state.bend) and since >= HOLD) then
    state.stretch, state.bend, since = s2, b2, 0
  end
  state.since = since
  local a = -rev
  if a < -math.pi then a = a + 2 * math.pi end
  stamp.params = {stretch = state.stretch, bend = state.bend, bend_axis = a}
end
