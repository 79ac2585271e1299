-- faceball: turn on the spot until the ball is straight ahead.
-- Direct set-points: rotation proportional to the ball's bearing.

local ball = chaos.lps_getLpo(BALL)
chaos.setNeeded(BALL, 1.0)
chaos.setVlin(0)
chaos.setVlat(0)

if ball.anchoring < 0.2 then
  -- Lost: turn towards the side where it was last.
  if ball.theta >= 0 then chaos.setVrot(60) else chaos.setVrot(-60) end
else
  local turn = 1.5 * ball.theta          -- deg/s per degree of bearing
  if turn > 120 then turn = 120 elseif turn < -120 then turn = -120 end
  if math.abs(ball.theta) < 3 then turn = 0 end
  chaos.setVrot(turn)
end
