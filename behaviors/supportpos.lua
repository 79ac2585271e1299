-- supportpos: stay about a metre behind and beside the ball (towards the
-- field's centre line), ready to take over, facing the ball.

local pos = chaos.gsGetMyPos()
local gb = chaos.getGlobalBall()
local ball = chaos.lps_getLpo(BALL)

local side = gb.y > 0 and -1 or 1
local tx, ty = gb.x - 900, gb.y + side * 700
-- Inside the field lines and out of the own goal area (penalties).
tx = math.max(-2400, math.min(2400, tx))
ty = math.max(-1500, math.min(1500, ty))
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
chaos.trackLandMarks()
