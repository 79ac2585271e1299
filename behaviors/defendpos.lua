-- defendpos: stand between the ball and the own net, a third of the way
-- from the net, facing the ball (fuzzy rules on the target point). The
-- target stays out of the own goal area (x < -2050, |y| < 650), with a
-- margin for the body and the pose error: a field player inside it is an
-- illegal defender.

local pos = chaos.gsGetMyPos()
local gb = chaos.getGlobalBall()
local ball = chaos.lps_getLpo(BALL)

-- Target on the line from the own net centre (-2700, 0) to the ball.
local tx = -2700 + (gb.x + 2700) / 3
local ty = gb.y / 3
if tx > -600 then tx = -600 end
if tx < -1800 and math.abs(ty) < 900 then tx = -1800 end
local h = math.rad(pos.theta)
local c, s = math.cos(h), math.sin(h)
local dx, dy = tx - pos.x, ty - pos.y
local fx, fy = c * dx + s * dy, -s * dx + c * dy

fuzzy.rule(fuzzy.up(fx, 300, 800), GO, "fast")
fuzzy.rule(fuzzy.tri(fx, 50, 300, 800), GO, "medium")
fuzzy.rule(fuzzy.tri(fx, -100, 0, 100), GO, "stop")
fuzzy.rule(fuzzy.down(fx, -300, -50), GO, "back")
fuzzy.rule(fuzzy.up(fy, 50, 300), STRAFE, "left")
fuzzy.rule(fuzzy.tri(fy, -80, 0, 80), STRAFE, "none")
fuzzy.rule(fuzzy.down(fy, -300, -50), STRAFE, "right")

local th = ball.theta
fuzzy.rule(fuzzy.up(th, 10, 50), TURN, "left")
fuzzy.rule(fuzzy.tri(th, -15, 0, 15), TURN, "none")
fuzzy.rule(fuzzy.down(th, -50, -10), TURN, "right")

fuzzy.need(fuzzy.ALWAYS, BALL)
