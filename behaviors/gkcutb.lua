-- gkcutb: cut the ball off — stand on the line between the ball and the
-- own net (NET2), or on the ball's path when it rolls towards the net.
-- Three strafe rules on the position relative to that line, three turn
-- rules, go = 0, and a kick with both arms when the ball is close and
-- clearing it is safe (the keeper faces away from its own net).

local ball = chaos.lps_getLpo(BALL)
local pos = chaos.gsGetMyPos()
local vel = chaos.getBallVel()

-- The ball out of sight (beyond the camera's reach, unseen for a
-- second, vouched for by no teammate): set by `goalkeeper`, which runs
-- this behavior through `gkclearb`.
local outOfSight = chaos.getGlobal("BALL_OUT_OF_SIGHT") or 0

local h = math.rad(pos.theta)
local c, s = math.cos(h), math.sin(h)
-- The own net's centre in the robot frame, from the global pose (the keeper
-- has its back to it; the pose changes smoothly, the LPO may not).
local gx, gy = -2700 - pos.x, 0 - pos.y
local net = { x = c * gx + s * gy, y = -s * gx + c * gy }
-- Ball velocity in the robot frame.
local vx, vy = c * vel.vx + s * vel.vy, -s * vel.vx + c * vel.vy
local speed = math.sqrt(vx * vx + vy * vy)

-- Direction of the line through the ball: towards the net, or along the
-- ball's path when it rolls towards the net.
local dx, dy = net.x - ball.x, net.y - ball.y
local dlen = math.max(1, math.sqrt(dx * dx + dy * dy))
dx, dy = dx / dlen, dy / dlen
local towards = 0
if speed > 1 then towards = (vx * dx + vy * dy) / speed end
local rolling = fuzzy.AND(fuzzy.up(speed, 100, 300), fuzzy.up(towards, 0.3, 0.7))
local lx = (1 - rolling) * dx + rolling * (speed > 1 and vx / speed or dx)
local ly = (1 - rolling) * dy + rolling * (speed > 1 and vy / speed or dy)
local ll = math.max(1e-6, math.sqrt(lx * lx + ly * ly))
lx, ly = lx / ll, ly / ll
-- The point of the line closest to the robot, and its lateral offset.
local t = -(ball.x * lx + ball.y * ly)
local py = ball.y + t * ly

fuzzy.rule(fuzzy.up(py, 0, 150), STRAFE, "left_fast")
fuzzy.rule(fuzzy.tri(py, -150, 0, 150), STRAFE, "none")
fuzzy.rule(fuzzy.down(py, -150, 0), STRAFE, "right_fast")

local th = ball.theta
fuzzy.rule(fuzzy.up(th, 0, 20), TURN, "left")
fuzzy.rule(fuzzy.tri(th, -20, 0, 20), TURN, "none")
fuzzy.rule(fuzzy.down(th, -20, 0), TURN, "right")

fuzzy.rule(fuzzy.ALWAYS, GO, "stop")

local close = fuzzy.AND(fuzzy.down(ball.rho, 250, 320), fuzzy.down(math.abs(th), 25, 40))
-- Safe: facing away from the own net, and the ball not rolling (a kick
-- freezes the keeper for a second).
local safe = fuzzy.AND(fuzzy.down(math.abs(pos.theta), 50, 80), fuzzy.down(speed, 150, 300))
fuzzy.kick(fuzzy.AND(close, safe), KICK_ARMS)

fuzzy.need(fuzzy.NOT(outOfSight), BALL)
