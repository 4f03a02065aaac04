-- Butterflies (the paper's cloth-wave and T-shirt examples). Before its cluster is born a
-- butterfly flies down onto its patch, fading in, and lands as the cluster is born (the
-- spawn clip folds its wings); it idles on the patch while the cluster lives, riding the
-- cloth; when the patch stops supporting it (its cluster fades out in grace, or ends) it
-- keeps its last transform, takes off, and fades out as it flies away. Nothing pops.
-- Brush clips used: spawn, idle, takeoff.

local BRUSH = "butterfly"
local SPAWN = clip_frames(BRUSH, "spawn")      -- frames the landing takes
local TAKEOFF = clip_frames(BRUSH, "takeoff")  -- frames the take-off takes
local RADIUS = brush_radius(BRUSH)
local WORLD_UP = vec3(0, 1, 0)
local FADE = 6                                 -- frames of fading in and out
local DROP = 3.0                               -- landing height, in butterfly radii
local TAU = 2 * math.pi
local BLEND = 0.2                               -- seconds of cross-fade from idle into take-off
local SIZE = params.size or 1                  -- butterfly radius over cluster radius
-- A closed garment's normals point out of it: sit on the side they point to even where it
-- faces down (params.outward = true); otherwise on the upper side of the surface.
local OUTWARD = params.outward == true

head = SPAWN
tail = TAKEOFF

function shade(cluster, stamp)
  stamp.brush = BRUSH
  local leaving = cluster.frame >= cluster.fade_start   -- the patch no longer holds it
  if not leaving then
    -- Sit on the upper (or outer) side of the surface when it has normals, else stand upright.
    local n = cluster.normal
    local up = length(n) > 0.5 and n or WORLD_UP
    if not OUTWARD and dot(up, WORLD_UP) < 0 then up = -up end
    local radius = cluster.steady_radius      -- held through a dip in grace
    local scale = SIZE * radius / RADIUS
    local to_birth = cluster.frames_to_birth
    if to_birth > 0 then
      -- Landing: down along the surface normal onto the patch, fading in.
      local t = to_birth / SPAWN
      stamp.position = cluster.center + up * (DROP * radius * t * t)
      stamp.opacity = smoothstep(0, FADE, SPAWN - to_birth + 1)
      stamp:play("spawn", {once = true, start = cluster.birth - SPAWN})
    else
      stamp.position = cluster.center
      stamp:play("idle", {loop = true, start = cluster.birth})
    end
    stamp.scale = scale
    -- Each butterfly faces its own way on the surface (a heading fixed per cluster).
    local a = rand(cluster.id, 3) * TAU
    local heading = vec3(math.cos(a), 0, math.sin(a))
    local forward = heading - up * dot(heading, up)
    if length(forward) < 1e-3 then forward = cross(up, vec3(1, 0, 0)) end
    stamp:orient(forward, up)
  else
    local left = cluster.fade_start + TAKEOFF - 1 - cluster.frame  -- frames of take-off left
    if left < 0 then
      stamp.visible = false                              -- flown away
      return
    end
    stamp:hold()                                         -- keep the last transform
    -- Once, from the first frame it leaves, cross-fading from the idle pose it was in.
    stamp:play("takeoff", {start = cluster.fade_start, blend = BLEND})
    stamp.opacity = smoothstep(0, FADE, left + 1)
  end
end
