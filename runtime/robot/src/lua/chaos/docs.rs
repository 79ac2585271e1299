//! One line of documentation per `chaos` function: the studio editor's insert
//! list and inspector show them; a test keeps the list complete.

/// Every `chaos` function with a call to insert and a one-line doc (the
/// editor's side list; a test keeps it equal to what `install` defines).
pub const DOCS: &[(&str, &str, &str)] = &[
    (
        "lps_getLpo",
        "chaos.lps_getLpo(BALL)",
        "LPS object: {rho, theta, anchoring, seen, age, x, y} (mm, degrees)",
    ),
    (
        "gsGetMyPos",
        "chaos.gsGetMyPos()",
        "global pose: {x, y, theta, quality, sx, sy, stheta}",
    ),
    (
        "getGlobalBall",
        "chaos.getGlobalBall()",
        "ball on the field: {x, y, quality, source}",
    ),
    (
        "getBallVel",
        "chaos.getBallVel()",
        "ball velocity in the field frame: {vx, vy} mm/s",
    ),
    (
        "getMates",
        "chaos.getMates()",
        "teammates: array of {id, x, y, theta, role, ballX, ballY, age}",
    ),
    (
        "setVlin",
        "chaos.setVlin(0)",
        "forward speed set-point, mm/s",
    ),
    (
        "setVlat",
        "chaos.setVlat(0)",
        "sideways speed set-point, mm/s (left positive)",
    ),
    (
        "setVrot",
        "chaos.setVrot(0)",
        "turn rate set-point, degrees/s (left positive)",
    ),
    (
        "setKick",
        "chaos.setKick(KICK_FORWARD)",
        "kick this cycle: KICK_FORWARD, KICK_HEAD, KICK_ARMS, KICK_LEFT, KICK_RIGHT",
    ),
    (
        "setNeeded",
        "chaos.setNeeded(BALL, 1.0)",
        "how much an object is needed, 0..1 (drives the camera)",
    ),
    (
        "trackLandMarks",
        "chaos.trackLandMarks()",
        "need the landmarks most useful for localisation",
    ),
    (
        "setBehavior",
        "chaos.setBehavior(\"lookball\")",
        "select the low-level behavior for this cycle",
    ),
    (
        "getRole",
        "chaos.getRole()",
        "this robot's role: {role, name, since}",
    ),
    (
        "bookBall",
        "chaos.bookBall()",
        "ask the team for the ball (distributed mutual exclusion)",
    ),
    (
        "releaseBookedBall",
        "chaos.releaseBookedBall()",
        "give the ball booking back",
    ),
    (
        "haveBookedBall",
        "chaos.haveBookedBall()",
        "booking state: {booked, owner}",
    ),
    (
        "getBehaviorInfo",
        "chaos.getBehaviorInfo()",
        "{timer, isNew}: ms since activation, 1 on the first run",
    ),
    (
        "setGlobal",
        "chaos.setGlobal(\"KEY\", INTEGER, 1)",
        "store a value that survives reloads (STRING, INTEGER, FLOAT)",
    ),
    (
        "getGlobal",
        "chaos.getGlobal(\"KEY\")",
        "a stored value, or nil",
    ),
    (
        "getCurrentState",
        "chaos.getCurrentState()",
        "game state: INITIAL, READY, SET, PLAYING, FINISHED, STANDBY or PENALIZED",
    ),
    (
        "setHfsmState",
        "chaos.setHfsmState(\"Machine/State\")",
        "report the active HFSM path (generated code calls it)",
    ),
    (
        "setHfsmTransitions",
        "chaos.setHfsmTransitions({})",
        "report the transitions tested this step (generated code calls it)",
    ),
    (
        "log",
        "chaos.log(\"text\")",
        "a line in the robot's log (same as print)",
    ),
];
