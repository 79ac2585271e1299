//! The `chaos` functions, by the paper's groups: data access, control
//! actions, coordination, persistence, and what goes beyond the paper.

use mlua::{Lua, Table, Value, Variadic};

use super::{
    BehaviorInfo, ChaosState, NAME_BYTES, Registry, TRANSITIONS_PER_STEP, api_error, as_integer,
    number_arg, object_arg, truncate, with_state,
};
use crate::body::Kick;
use crate::hfsm::explain::TransitionTest;
use crate::lua::globals::{GlobalType, GlobalValue};
use crate::objects::ObjectId;
use crate::role::Role;

/// Data access. The four functions scripts call most are C functions
/// ([`crate::lua::cfn::data`]) that return their numbers as several
/// values; Lua wrappers ([`super::TABLES_LUA`]) make the tables.
pub(super) fn data_access(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.extend(crate::lua::cfn::data::functions(lua)?);
    functions.push((
        "getMates",
        lua.create_function(|lua, ()| {
            let mates = with_state(lua, |s| s.inputs.mates.clone())?;
            let arr = lua.create_table_with_capacity(mates.len(), 0)?;
            for (i, m) in mates.iter().enumerate() {
                let t = lua.create_table_with_capacity(0, 8)?;
                t.set("id", m.id)?;
                t.set("x", m.x)?;
                t.set("y", m.y)?;
                t.set("theta", m.theta)?;
                t.set("role", m.role)?;
                t.set("ballX", m.ball_x)?;
                t.set("ballY", m.ball_y)?;
                t.set("age", m.age)?;
                arr.set(i + 1, t)?;
            }
            Ok(arr)
        })?,
    ));
    Ok(())
}

/// Control actions.
pub(super) fn control_actions(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    for (name, pick) in [("setVlin", 0_usize), ("setVlat", 1), ("setVrot", 2)] {
        functions.push((
            name,
            lua.create_function(move |lua, v: Value| {
                let v = number_arg(lua, name, &v)?;
                with_state(lua, |s| s.frame.direct[pick] = Some(v))
            })?,
        ));
    }
    functions.push((
        "setKick",
        lua.create_function(|lua, id: Value| {
            let kick = match as_integer(&id) {
                Some(0) => None,
                Some(k) => Some(Kick::from_lua(k).ok_or_else(|| {
                    api_error(lua, format!("setKick: unknown kick {k} (use KICK_FORWARD, KICK_HEAD, KICK_ARMS, KICK_LEFT, KICK_RIGHT or KICK_NONE)"))
                })?),
                None => return Err(api_error(lua, format!("setKick: expected a kick constant, got {}", id.type_name()))),
            };
            with_state(lua, |s| {
                if let Some(k) = kick {
                    s.kick(k, 1.0);
                }
            })
        })?,
    ));
    functions.push((
        "setNeeded",
        lua.create_function(|lua, (index, value): (Value, Value)| {
            let object = object_arg(lua, "setNeeded", &index)?;
            let v = number_arg(lua, "setNeeded", &value)?;
            with_state(lua, |s| s.need(object, v, false))
        })?,
    ));
    functions.push((
        "trackLandMarks",
        lua.create_function(|lua, ()| with_state(lua, track_landmarks))?,
    ));
    functions.push((
        "setBehavior",
        lua.create_function(|lua, name: Value| {
            let Value::String(name) = name else {
                return Err(api_error(
                    lua,
                    format!(
                        "setBehavior: expected a behavior name, got {}",
                        name.type_name()
                    ),
                ));
            };
            // A name is at most 64 characters (anything longer fails to run).
            let bytes = name.as_bytes();
            let name =
                String::from_utf8_lossy(&bytes[..bytes.len().min(NAME_BYTES + 1)]).into_owned();
            with_state(lua, |s| s.outputs.behavior = Some(name))
        })?,
    ));
    Ok(())
}

/// Coordination.
pub(super) fn coordination(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.push((
        "getRole",
        lua.create_function(|lua, ()| {
            let (role, since, now) = with_state(lua, |s| {
                (s.inputs.role, s.inputs.role_since_ms, s.inputs.now_ms)
            })?;
            let t = lua.create_table_with_capacity(0, 3)?;
            t.set("role", role.map_or(0, Role::lua_value))?;
            t.set("name", role.map_or("none", Role::name))?;
            t.set("since", now.saturating_sub(since))?;
            Ok(t)
        })?,
    ));
    functions.push((
        "bookBall",
        // True when this robot holds the ball (with teammates, once the
        // team has agreed; until then the request stands).
        lua.create_function(|lua, ()| {
            with_state(lua, |s| {
                s.outputs.booking = Some(true);
                if s.inputs.team_booking {
                    s.inputs.ball_holder.is_some_and(|(_, mine)| mine)
                } else {
                    s.ball_booked = true;
                    true
                }
            })
        })?,
    ));
    functions.push((
        "releaseBookedBall",
        lua.create_function(|lua, ()| {
            with_state(lua, |s| {
                s.outputs.booking = Some(false);
                s.ball_booked = false;
            })
        })?,
    ));
    functions.push((
        "haveBookedBall",
        lua.create_function(|lua, ()| {
            let holder = with_state(lua, |s| {
                if s.inputs.team_booking {
                    s.inputs.ball_holder.map(|(p, _)| p)
                } else {
                    s.ball_booked.then_some(s.inputs.my_id)
                }
            })?;
            let t = lua.create_table_with_capacity(0, 2)?;
            t.set("booked", holder.is_some())?;
            if let Some(owner) = holder {
                t.set("owner", owner)?;
            }
            Ok(t)
        })?,
    ));
    Ok(())
}

/// Persistence.
pub(super) fn persistence(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.push((
        "getBehaviorInfo",
        lua.create_function(|lua, ()| {
            let info = with_state(lua, |s| s.behavior_info)?;
            let t = lua.create_table_with_capacity(0, 2)?;
            t.set("timer", info.timer_ms)?;
            t.set("isNew", i64::from(info.is_new))?;
            Ok(t)
        })?,
    ));
    functions.push((
        "setGlobal",
        lua.create_function(|lua, (key, ty, value): (Value, Value, Value)| {
            let Value::String(key) = key else {
                return Err(api_error(lua, format!("setGlobal: the key must be a string, got {}", key.type_name())));
            };
            let bound = with_state(lua, |s| s.limits.globals_bytes)?;
            let value_len = match &value {
                Value::String(v) => v.as_bytes().len(),
                _ => 0,
            };
            if key.as_bytes().len() + value_len > bound {
                return Err(api_error(lua, format!("setGlobal: {} bytes is more than the {bound} the globals may take", key.as_bytes().len() + value_len)));
            }
            let key = key.to_string_lossy();
            let ty = as_integer(&ty).and_then(GlobalType::from_lua).ok_or_else(|| {
                api_error(lua, format!("setGlobal(\"{key}\"): unknown type {ty:?} (use STRING, INTEGER or FLOAT)"))
            })?;
            let globals = with_state(lua, |s| std::sync::Arc::clone(&s.globals))?;
            let result = match globals.lock() {
                Ok(mut g) => g.set(&key, ty, &value).map_err(|e| e.to_string()),
                Err(_) => Err("setGlobal: the globals are unavailable".to_owned()),
            };
            result.map_err(|msg| api_error(lua, msg))
        })?,
    ));
    functions.push((
        "getGlobal",
        lua.create_function(|lua, key: mlua::LuaString| {
            let key = key.to_string_lossy();
            let globals = with_state(lua, |s| std::sync::Arc::clone(&s.globals))?;
            let v = globals.lock().ok().and_then(|g| g.get(&key).cloned());
            Ok(match v {
                None => Value::Nil,
                Some(GlobalValue::Integer(i)) => Value::Integer(i),
                Some(GlobalValue::Float(f)) => Value::Number(f),
                Some(GlobalValue::String(s)) => Value::String(lua.create_string(&s)?),
            })
        })?,
    ));
    functions.push((
        "getCurrentState",
        lua.create_function(|lua, ()| with_state(lua, |s| s.inputs.game_state))?,
    ));
    Ok(())
}

/// Beyond the paper.
pub(super) fn beyond_the_paper(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.push((
        "setHfsmState",
        lua.create_function(|lua, (path, entered): (mlua::LuaString, Option<bool>)| {
            let max = with_state(lua, |s| s.limits.hfsm_path_bytes)?;
            let bytes = path.as_bytes();
            let path = truncate(
                &String::from_utf8_lossy(&bytes[..bytes.len().min(max + 4)]),
                max,
            );
            with_state(lua, |s| {
                s.outputs.hfsm_path = Some(path);
                if entered == Some(true) {
                    // Entering a state restarts getBehaviorInfo().
                    s.outputs.hfsm_entered = true;
                    s.hfsm_state_since = Some(s.inputs.now_ms);
                    s.behavior_info = BehaviorInfo {
                        timer_ms: 0,
                        is_new: true,
                    };
                }
            })
        })?,
    ));
    // The field names, made once (a step reports every transition it
    // tested, and a key made from a Rust string is hashed each time).
    let [level, machine, name, from, to, result] =
        ["level", "machine", "name", "from", "to", "result"].map(|k| lua.create_string(k));
    let (level, machine, name, from, to, result) = (level?, machine?, name?, from?, to?, result?);
    functions.push((
        "setHfsmTransitions",
        lua.create_function(move |lua, list: Table| {
            let mut tests = Vec::new();
            let text = |t: &Table, k: &mlua::LuaString| -> mlua::Result<String> {
                Ok(match t.get::<Value>(k)? {
                    Value::String(s) => {
                        let b = s.as_bytes();
                        truncate(
                            &String::from_utf8_lossy(&b[..b.len().min(NAME_BYTES + 4)]),
                            NAME_BYTES,
                        )
                    }
                    _ => String::new(),
                })
            };
            for t in list.sequence_values::<Table>().take(TRANSITIONS_PER_STEP) {
                let t = t?;
                tests.push(TransitionTest {
                    level: t.get::<Option<u32>>(&level)?.unwrap_or(0),
                    machine: text(&t, &machine)?,
                    name: text(&t, &name)?,
                    from: text(&t, &from)?,
                    to: text(&t, &to)?,
                    result: t.get::<Option<bool>>(&result)?.unwrap_or(false),
                });
            }
            with_state(lua, |s| s.outputs.hfsm_transitions = tests)
        })?,
    ));
    let log = lua.create_function(|lua, args: Variadic<Value>| {
        let (room, max) = with_state(lua, |s| (s.log_room(), s.limits.log_line_bytes))?;
        if !room {
            return with_state(lua, |s| s.log(String::new()));
        }
        // Only what fits in a line is copied; the rest is counted.
        let mut line: Vec<u8> = Vec::new();
        let mut total = 0usize;
        for (i, a) in args.iter().enumerate() {
            // Numbers as Lua's tostring writes them ("0.0" for a float zero).
            let text = match a {
                Value::Integer(_) | Value::Number(_) | Value::String(_) => {
                    lua.coerce_string(a.clone())?.map(|s| s.as_bytes().to_vec())
                }
                _ => None,
            };
            let text = match text {
                Some(t) => t,
                None => a.to_string()?.into_bytes(),
            };
            if i > 0 {
                total += 1;
                if line.len() < max + 4 {
                    line.push(b'\t');
                }
            }
            total += text.len();
            let keep = (max + 4).saturating_sub(line.len()).min(text.len());
            line.extend_from_slice(&text[..keep]);
        }
        let text = String::from_utf8_lossy(&line);
        let text = if total > max {
            let mut end = max.saturating_sub(24).min(text.len());
            while !text.is_char_boundary(end) {
                end -= 1;
            }
            format!("{}… [{} bytes cut]", &text[..end], total - end)
        } else {
            text.into_owned()
        };
        crate::lua::limits::charge_bytes(lua, total as u64, 1)?;
        with_state(lua, |s| s.log(text))
    })?;
    functions.push(("log", log.clone()));
    Ok(())
}

/// `trackLandMarks()`: needs for the two landmarks most useful for
/// localisation — the least recently seen among those the head can reach
/// (or whose position is unknown, which makes the camera scan) — growing
/// with the time since they were seen, up to 0.9.
fn track_landmarks(s: &mut ChaosState) {
    let reach = s.inputs.head_reach_deg;
    let mut candidates: Vec<(ObjectId, u64)> = ObjectId::LANDMARKS
        .iter()
        .filter_map(|&o| {
            let v = &s.inputs.lps[o.index()];
            let usable = !s.inputs.expected[o.index()] || v.theta.abs() <= reach;
            usable.then_some((o, v.age))
        })
        .collect();
    candidates.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    for &(o, age) in candidates.iter().take(2) {
        let need = 0.9 * (age as f64 / 4000.0).min(1.0);
        s.need(o, need, false);
    }
}
