-- dokick: get behind the ball on the line from NET1 and kick it (fuzzy).
-- The approach is steered by rules on a target point behind the ball; the
-- kick rule fires when the ball is in the kick zone and the robot faces
-- the net. Perception comes from trackbnet1.

local ball = chaos.lps_getLpo(BALL)
local net = chaos.lps_getLpo(NET1)
local known = fuzzy.up(ball.anchoring, 0.15, 0.4)
local lost = fuzzy.NOT(known)

local function clamp(v, lo, hi) return math.max(lo, math.min(hi, v)) end

-- The aim: NET1's centre, or AIM_Y mm beside it along the goal line (a
-- global the attacker sets: the keeper and a defender stand on the line
-- from the ball to the centre, so a shot at the centre hits them).
local pos = chaos.gsGetMyPos()
local aimY = chaos.getGlobal("AIM_Y") or 0
local h = math.rad(pos.theta)
local ax, ay = net.x + math.sin(h) * aimY, net.y + math.cos(h) * aimY

-- Unit vector from the ball to the aim, robot frame.
local gx, gy = ax - ball.x, ay - ball.y
local gd = math.sqrt(gx * gx + gy * gy)
if gd < 1 then gx, gy, gd = 1, 0, 1 end
local ux, uy = gx / gd, gy / gd
-- How far round the ball the robot stands from its place behind it (deg).
local rx, ry = -ball.x, -ball.y
local rd = math.max(1, math.sqrt(rx * rx + ry * ry))
local off = math.deg(math.acos(clamp(-(rx * ux + ry * uy) / rd, -1, 1)))
-- The direction of the kick relative to the robot's heading (deg).
local heading = math.deg(math.atan(uy, ux))

local onLine = fuzzy.down(off, 15, 50)
-- In the opponent half and far from the aim: dribble (walk through the
-- ball along the line) rather than shoot from afar, where field players
-- stop most shots; shoot from about 2 m.
local gb = chaos.getGlobalBall()
local dribble = fuzzy.AND(fuzzy.up(gb.x, -200, 200), fuzzy.up(gd, 1300, 1900))
-- Target: right behind the ball when on the line (beyond it, to push it,
-- when dribbling), further out and to the side while walking round it.
local back = 150 + 250 * (1 - onLine) - 450 * fuzzy.AND(dribble, onLine)
local tx, ty = ball.x - back * ux, ball.y - back * uy
-- Far round the wrong side: aim beside the ball instead (blended in, so the
-- target moves continuously).
local around = fuzzy.up(off, 45, 90)
local side = (rx * uy - ry * ux) >= 0 and 1 or -1
tx = (1 - around) * tx + around * (ball.x - 200 * ux - side * 300 * uy)
ty = (1 - around) * ty + around * (ball.y - 200 * uy + side * 300 * ux)
-- Never beyond a field line (a robot whose centre leaves the field is
-- penalised): the target is clamped inside them, in the field frame.
local c, s = math.cos(h), math.sin(h)
local fx, fy = pos.x + c * tx - s * ty, pos.y + s * tx + c * ty
local lx, ly = math.max(-2600, math.min(2600, fx)), math.max(-1700, math.min(1700, fy))
if lx ~= fx or ly ~= fy then
  local dx, dy = lx - pos.x, ly - pos.y
  tx, ty = c * dx + s * dy, -s * dx + c * dy
end
-- The ball close to a line: the robot may not get behind it; any kick
-- that sends it towards the aim side does.
local nearLine = fuzzy.OR(fuzzy.up(math.abs(gb.y), 1400, 1550), fuzzy.up(math.abs(gb.x), 2300, 2450))

-- Kick when the ball is in the zone and the robot faces along the line.
local inZone = fuzzy.AND(fuzzy.down(ball.rho, 240, 290), fuzzy.down(math.abs(ball.theta), 10, 18))
local facing = fuzzy.down(math.abs(heading), 12, 25)
local roughly = fuzzy.down(math.abs(heading), 50, 70)
local shoot = fuzzy.AND(facing, onLine, fuzzy.NOT(dribble))
fuzzy.kick(fuzzy.AND(known, inZone, fuzzy.OR(shoot, fuzzy.AND(nearLine, roughly))), KICK_FORWARD)

-- Forward / backward on the target's x (a fuzzy partition).
fuzzy.rule(fuzzy.AND(known, fuzzy.up(tx, 400, 800), fuzzy.down(math.abs(ball.theta), 20, 40)), GO, "fast")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(tx, 150, 400, 800)), GO, "medium")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(tx, 0, 150, 400)), GO, "slow")
fuzzy.rule(fuzzy.OR(lost, fuzzy.tri(tx, -200, 0, 150)), GO, "stop")
fuzzy.rule(fuzzy.AND(known, fuzzy.down(tx, -200, 0)), GO, "back")

-- Sideways on the target's y.
fuzzy.rule(fuzzy.AND(known, fuzzy.up(ty, 120, 300)), STRAFE, "left_fast")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(ty, 0, 120, 300)), STRAFE, "left")
fuzzy.rule(fuzzy.OR(lost, fuzzy.tri(ty, -120, 0, 120)), STRAFE, "none")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(ty, -300, -120, 0)), STRAFE, "right")
fuzzy.rule(fuzzy.AND(known, fuzzy.down(ty, -300, -120)), STRAFE, "right_fast")

-- Face the ball from afar, the kick direction when close.
local closeBall = fuzzy.down(ball.rho, 450, 700)
local aim = closeBall * heading + (1 - closeBall) * ball.theta
fuzzy.rule(fuzzy.AND(known, fuzzy.up(aim, 25, 60)), TURN, "left_fast")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(aim, 8, 25, 60)), TURN, "left")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(aim, 0, 8, 25)), TURN, "left_slow")
fuzzy.rule(fuzzy.OR(lost, fuzzy.tri(aim, -8, 0, 8)), TURN, "none")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(aim, -25, -8, 0)), TURN, "right_slow")
fuzzy.rule(fuzzy.AND(known, fuzzy.tri(aim, -60, -25, -8)), TURN, "right")
fuzzy.rule(fuzzy.AND(known, fuzzy.down(aim, -60, -25)), TURN, "right_fast")
-- Lost: turn towards where it was.
fuzzy.rule(fuzzy.AND(lost, fuzzy.up(ball.theta, -1, 1)), TURN, "left")
fuzzy.rule(fuzzy.AND(lost, fuzzy.down(ball.theta, -1, 1)), TURN, "right")

fuzzy.use(fuzzy.ALWAYS, "trackbnet1")
