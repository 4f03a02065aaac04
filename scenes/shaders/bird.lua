-- Birds (the paper's splash example): flap while the cluster rises, glide while it falls,
-- heading along the velocity, banked into turns a little. Brush clips used: flap, glide.

local BRUSH = "bird"
local RADIUS = brush_radius(BRUSH)
local WORLD_UP = vec3(0, 1, 0)
local HYSTERESIS = 0.05     -- vertical speed (units/s) needed to switch between flap and glide

function shade(cluster, stamp)
  stamp.brush = BRUSH
  stamp.position = cluster.center
  stamp.scale = cluster.radius / RADIUS
  local v = cluster.velocity
  if length(v) > 1e-6 then stamp:orient(v, WORLD_UP) end

  -- Switch only when the vertical motion is clear, so birds do not flicker between clips.
  local state = stamp.state
  if state.flapping == nil then state.flapping = v.y >= 0 end
  if v.y > HYSTERESIS then state.flapping = true
  elseif v.y < -HYSTERESIS then state.flapping = false end

  if state.flapping then
    -- Random phase per bird, so a flock does not flap in unison.
    stamp:play("flap", {loop = true, offset = rand(cluster.id, 7) * clip_seconds(BRUSH, "flap")})
  else
    stamp:play("glide", {loop = true})
  end
end
