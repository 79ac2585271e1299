-- alignbnet1: circle around the ball until NET1 is right behind it,
-- keeping the ball in front at about 250 mm.

local ball = chaos.lps_getLpo(BALL)
local net = chaos.lps_getLpo(NET1)

-- Always need the ball; look for the net when the ball is close (the
-- paper's trackbnet1 rules).
chaos.setNeeded(BALL, ball.anchoring > 0.8 and 0.6 or 1.0)
if ball.rho < 600 and net.anchoring < 0.6 then
  chaos.setNeeded(NET1, 0.7)
end

local function clamp(v, lo, hi) return math.max(lo, math.min(hi, v)) end

if ball.anchoring < 0.2 then
  chaos.setVlin(0)
  chaos.setVlat(0)
  chaos.setVrot(ball.theta >= 0 and 60 or -60)
  return
end

-- Angle between the net and the ball as seen from the robot.
local diff = net.theta - ball.theta
if diff > 180 then diff = diff - 360 elseif diff < -180 then diff = diff + 360 end

chaos.setVrot(clamp(2.0 * ball.theta, -120, 120))
chaos.setVlin(clamp(1.5 * (ball.rho - 250), -150, 250))
-- Net left of the ball: step right (and vice versa); stop when aligned.
if math.abs(diff) < 5 then
  chaos.setVlat(0)
else
  chaos.setVlat(clamp(-4.0 * diff, -200, 200))
end
