-- Springs (the paper's procedural example): the spring's axis follows the velocity, it
-- stretches with speed, bends with the curvature of the cluster's path, and twists more
-- and more as it ages. It grows in over the frames before its cluster is born and shrinks
-- away after it ends, so none pops. The bend's plane follows the path's curvature normal
-- (bend_axis, in the spring's own frame). Procedural brush "spring" with params stretch, bend,
-- bend_axis, twist.

local BRUSH = "spring"
local RADIUS = brush_radius(BRUSH)
local STRETCH_PER_SPEED = 0.5   -- extra length (fraction) per unit of speed per radius
local BEND_GAIN = 1.0           -- bend (radians) per unit of curvature times radius
local TWIST_RATE = 1.5          -- radians per second of age
local GROW, SHRINK = 4, 4       -- frames of growing in before birth and shrinking after death

head = GROW
tail = SHRINK

function shade(cluster, stamp)
  stamp.brush = BRUSH
  local r = cluster.steady_radius                 -- held through a dip in grace

  stamp.position = cluster.moving_center
  stamp.scale = presence(cluster, GROW, SHRINK) * r / RADIUS
  if cluster.speed > 1e-6 then stamp.up = cluster.velocity end   -- the axis along the motion

  -- The curvature normal: the change of velocity across this frame, less its part along
  -- the motion, taken into the spring's frame; the spring bends towards +X turned by
  -- bend_axis about its axis +Y (right-handed: +X goes to (cos a, 0, −sin a)).
  local bend_axis = 0
  local v = cluster.velocity
  local dv = cluster:at(cluster.frame + 1).velocity - cluster:at(cluster.frame - 1).velocity
  if cluster.speed > 1e-6 then
    local along = v / cluster.speed
    local n = stamp.orientation:inverse() * (dv - along * dot(dv, along))
    if n.x * n.x + n.z * n.z > 1e-12 then bend_axis = math.atan(-n.z, n.x) end
  end

  stamp.params = {
    stretch = 1 + clamp(cluster.speed / r * STRETCH_PER_SPEED, 0, 2),
    bend = clamp(cluster.trajectory_curvature * r * BEND_GAIN, 0, 1.5),
    bend_axis = bend_axis,
    twist = cluster.age / cluster.fps * TWIST_RATE,
  }
end
