-- go2ball: walk to the ball and stop with it at the chest.
-- Direct set-points; while the ball is well anchored the head may glance
-- at landmarks (trackLandMarks) to keep the robot localised.

local ball = chaos.lps_getLpo(BALL)
local STOP = 200        -- mm from the body centre (ball touching the chest ~ 153)

if ball.anchoring > 0.7 then
  chaos.setNeeded(BALL, 0.6)
  chaos.trackLandMarks()
else
  chaos.setNeeded(BALL, 1.0)
end

if ball.anchoring < 0.2 then
  chaos.setVlin(0)
  chaos.setVlat(0)
  if ball.theta >= 0 then chaos.setVrot(70) else chaos.setVrot(-70) end
  return
end

local bearing = ball.theta
local turn = 2.0 * bearing
if turn > 120 then turn = 120 elseif turn < -120 then turn = -120 end
chaos.setVrot(turn)

local dist = ball.rho - STOP
local speed = 0
if dist > 0 then
  speed = math.min(350, 80 + 1.2 * dist)
  -- Walk less while the ball is off to the side.
  speed = speed * math.max(0, math.cos(math.rad(bearing)))
end
chaos.setVlin(speed)
-- Side-step when close and the ball is off-centre.
if ball.rho < 500 then
  chaos.setVlat(math.max(-150, math.min(150, 1.5 * ball.y)))
else
  chaos.setVlat(0)
end
