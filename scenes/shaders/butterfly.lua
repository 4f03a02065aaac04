-- Butterflies (the paper's cloth-wave and T-shirt examples). Each cluster spawns one
-- butterfly that plays "spawn" once, then loops "idle" while the cluster lives. When the
-- cluster dies the butterfly keeps its last transform and plays "takeoff" once.
-- Brush clips used: spawn, idle, takeoff.

local BRUSH = "butterfly"
local SPAWN = clip_frames(BRUSH, "spawn")   -- frames the spawn clip lasts
local RADIUS = brush_radius(BRUSH)
local WORLD_UP = vec3(0, 1, 0)
local ONCE = {once = true}

tail = clip_frames(BRUSH, "takeoff")        -- keep shading until take-off has played

function shade(cluster, stamp)
  stamp.brush = BRUSH
  if cluster.alive then
    stamp.position = cluster.center
    stamp.scale = cluster.radius / RADIUS
    -- Sit on the surface when it has normals, else stand upright.
    local n = cluster.normal
    stamp.up = length(n) > 0.5 and n or WORLD_UP
    if cluster.age < SPAWN then
      stamp:play("spawn", ONCE)                          -- starts at the birth frame
    else
      stamp:play("idle", {loop = true, start = cluster.birth + SPAWN})
    end
  else
    stamp:hold()                                         -- keep the last transform
    stamp:play("takeoff", {start = cluster.death + 1})   -- once, from the frame after death
  end
end
