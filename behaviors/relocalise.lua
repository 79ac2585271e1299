-- relocalise: the pose estimate has stayed poor (the robot was moved, or
-- pushed about without seeing anything): stop, and turn slowly on the spot
-- so the camera sweeps the field, needing the landmarks seen least
-- recently. A robot that does not know where it is would otherwise chase
-- the ball towards the wrong net or out of the field.

local ball = chaos.lps_getLpo(BALL)

fuzzy.rule(fuzzy.ALWAYS, GO, "stop")
fuzzy.rule(fuzzy.ALWAYS, STRAFE, "none")
-- Turn towards the ball's side, so that the ball is soon in view again
-- (the direction is kept while the bearing crosses zero).
if ball.theta > 30 then
  relocaliseTurn = 1
elseif ball.theta < -30 then
  relocaliseTurn = -1
end
relocaliseTurn = relocaliseTurn or 1
fuzzy.rule(fuzzy.ALWAYS, TURN, relocaliseTurn > 0 and "left" or "right")

chaos.trackLandMarks()
-- The ball a little less than the landmarks, but still now and then.
fuzzy.need(0.5, BALL)
