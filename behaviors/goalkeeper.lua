-- goalkeeper: the top of the paper's keeper hierarchy (Fig. 7). Three
-- meta-rules: scan for objects while the ball is unknown, localise when
-- the pose is poor and the ball is no threat, clear the ball otherwise.

local ball = chaos.lps_getLpo(BALL)
local pos = chaos.gsGetMyPos()
local vel = chaos.getBallVel()

-- The ball out of sight: believed beyond the camera's reach and unseen
-- for a second, and no teammate reporting a ball within a metre of it
-- (alone, or the ball was moved: look for it instead of at it).
local outOfSight = fuzzy.AND(fuzzy.up(ball.age, 900, 1000), fuzzy.up(ball.rho, 2900, 3000))
if outOfSight > 0 then
  local p = pos
  local h = math.rad(p.theta)
  local c, s = math.cos(h), math.sin(h)
  local bx, by = p.x + c * ball.x - s * ball.y, p.y + s * ball.x + c * ball.y
  for _, m in ipairs(chaos.getMates()) do
    local dx, dy = m.ballX - bx, m.ballY - by
    if m.age < 1000 and dx * dx + dy * dy < 1000 * 1000 then outOfSight = 0 end
  end
end
-- For the sub-behaviors that need the ball too (gkclearb, gkcutb).
chaos.setGlobal("BALL_OUT_OF_SIGHT", FLOAT, outOfSight)

local known = fuzzy.up(ball.anchoring, 0.05, 0.3)
local poseBad = fuzzy.down(pos.quality, 0.25, 0.5)
local speed = math.sqrt(vel.vx * vel.vx + vel.vy * vel.vy)
-- A threat: the ball close, or rolling towards the own half.
local threat = fuzzy.OR(fuzzy.down(ball.rho, 1500, 2500), fuzzy.AND(fuzzy.up(-vel.vx, 150, 400), fuzzy.up(speed, 150, 400)))

fuzzy.use(fuzzy.NOT(known), "gkscanobj")
fuzzy.use(fuzzy.AND(poseBad, fuzzy.OR(fuzzy.NOT(threat), fuzzy.NOT(known))), "gklocalize")
-- Inside the own net or behind the goal line (pushed, or lost): get out
-- first (a keeper whose centre is beyond the line is leaving the field).
local out = fuzzy.down(pos.x, -2660, -2560)
fuzzy.use(fuzzy.AND(known, fuzzy.NOT(out)), "gkclearb")
fuzzy.use(out, "gkkeepout")
-- Watch the ball; less when it is far and still, so landmarks get a look.
fuzzy.need(fuzzy.AND(fuzzy.OR(0.6, threat, fuzzy.NOT(known)), fuzzy.NOT(outOfSight)), BALL)
