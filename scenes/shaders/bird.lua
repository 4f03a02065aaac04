-- Birds (the paper's splash example): flap while the cluster rises, glide while it falls,
-- heading along the velocity. Nothing pops: a bird grows in over the frames before its
-- cluster is born and shrinks away after it ends (into the receiver when it merges); a
-- bird born from a split starts on its parent and fades in as it flies apart.
-- Birds stretch along their flight with speed (deformer `stretch`, volume kept).
-- Brush clips used: flap, glide; param stretch.

local BRUSH = "bird"
local RADIUS = brush_radius(BRUSH)
local WORLD_UP = vec3(0, 1, 0)
local HYSTERESIS = 0.05     -- vertical speed (units/s) needed to switch between flap and glide
local GROW, SHRINK = 4, 6   -- frames of growing in before birth and shrinking after death
local SPLIT_FRAMES = 6      -- frames a split child takes to leave its parent
local STRETCH_PER_SPEED = 0.1   -- extra length (fraction) per body radius per second of speed
local MAX_STRETCH = 1.4

head = GROW
tail = SHRINK

function shade(cluster, stamp)
  stamp.brush = BRUSH
  local state = stamp.state
  local radius = cluster.steady_radius          -- held through a dip in grace

  local position, size = cluster.moving_center, radius
  local parent = cluster.split_from
  if parent then
    local apart = separation(cluster, SPLIT_FRAMES)
    position = lerp(parent.center, position, apart)
    size = lerp(parent.steady_radius, radius, apart)
  end
  local into = cluster.merge_into
  if into then position = lerp(position, into.center, merging(cluster, SHRINK)) end

  local present = presence(cluster, GROW, SHRINK)
  stamp.position = position
  if parent and cluster.frames_to_birth > 0 then
    stamp.scale = size / RADIUS
    stamp.opacity = present
  else
    stamp.scale = present * size / RADIUS
  end
  local v = cluster.velocity
  if length(v) > 1e-6 then stamp:orient(v, WORLD_UP) end

  -- Switch only when the vertical motion is clear, so birds do not flicker between clips.
  if state.flapping == nil then state.flapping = v.y >= 0 end
  if v.y > HYSTERESIS then state.flapping = true
  elseif v.y < -HYSTERESIS then state.flapping = false end

  if state.flapping then
    -- Random phase per bird, so a flock does not flap in unison.
    stamp:play("flap", {loop = true, offset = rand(cluster.id, 7) * clip_seconds(BRUSH, "flap")})
  else
    stamp:play("glide", {loop = true})
  end
  stamp.params = {stretch = clamp(1 + STRETCH_PER_SPEED * cluster.speed / math.max(size, 1e-6), 1, MAX_STRETCH)}
end
