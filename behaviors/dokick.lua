-- dokick: get behind the ball on the line from NET1 and kick it forward.
-- Direct set-points (the fuzzy version comes with the HBM).

local ball = chaos.lps_getLpo(BALL)
local net = chaos.lps_getLpo(NET1)

local function clamp(v, lo, hi) return math.max(lo, math.min(hi, v)) end

chaos.setNeeded(BALL, ball.anchoring > 0.85 and 0.6 or 1.0)
if ball.rho < 800 and net.anchoring < 0.5 then
  chaos.setNeeded(NET1, 0.7)
end

if ball.anchoring < 0.2 then
  chaos.setVlin(0)
  chaos.setVlat(0)
  chaos.setVrot(ball.theta >= 0 and 70 or -70)
  return
end

-- Unit vector from the ball to the net, robot frame.
local gx, gy = net.x - ball.x, net.y - ball.y
local gd = math.sqrt(gx * gx + gy * gy)
if gd < 1 then gx, gy, gd = 1, 0, 1 end
local ux, uy = gx / gd, gy / gd

-- How far round the ball the robot stands from where it should (degrees):
-- 0 when the robot is right behind the ball on the ball-net line.
local rx, ry = -ball.x, -ball.y                 -- robot seen from the ball
local rd = math.max(1, math.sqrt(rx * rx + ry * ry))
local off = math.deg(math.acos(clamp(-(rx * ux + ry * uy) / rd, -1, 1)))

-- Heading error: the robot should face along the ball-net line.
local heading = math.deg(math.atan(uy, ux))

if off < 25 and ball.rho < 260 and math.abs(ball.theta) < 15 and math.abs(heading) < 20 then
  chaos.setVlin(0)
  chaos.setVlat(0)
  chaos.setVrot(0)
  chaos.setKick(KICK_FORWARD)
  return
end

-- Target: behind the ball, further out while the robot is still off the line
-- (so it walks round the ball rather than through it).
local back = off < 25 and 150 or 350
local tx, ty = ball.x - back * ux, ball.y - back * uy
if off >= 60 then
  -- Walk round: aim beside the ball, on the robot's side.
  local side = (rx * uy - ry * ux) >= 0 and 1 or -1
  tx = ball.x - 200 * ux + side * 300 * (-uy)
  ty = ball.y - 200 * uy + side * 300 * ux
end
local td = math.sqrt(tx * tx + ty * ty)
local speed = clamp(60 + 1.5 * td, 0, 300)
chaos.setVlin(clamp(speed * tx / math.max(td, 1), -200, 350))
chaos.setVlat(clamp(speed * ty / math.max(td, 1), -250, 250))
-- Face the ball from afar, the net direction when close.
local aim = ball.rho > 500 and ball.theta or heading
chaos.setVrot(clamp(2.0 * aim, -120, 120))
