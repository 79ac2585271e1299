//! Templates for a new project: empty, or a copy of one of the shipped
//! projects (built into the studio, so they are there wherever it runs),
//! renamed after the new file.

use runtime::hfsm::Project;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Template {
    /// One machine with one state.
    #[default]
    Empty,
    /// The paper's attacker: face the ball, go to it, score.
    Attacker,
    /// The goalkeeper.
    Goalie,
    /// A field player: attacker, defender and supporter by role.
    FieldPlayer,
}

impl Template {
    pub const ALL: [Template; 4] = [
        Template::Empty,
        Template::Attacker,
        Template::Goalie,
        Template::FieldPlayer,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Template::Empty => "Empty (one machine, one state)",
            Template::Attacker => "Attacker (the paper's: face the ball, go to it, score)",
            Template::Goalie => "Goalkeeper",
            Template::FieldPlayer => "Field player (attacker, defender, supporter by role)",
        }
    }

    fn text(self) -> Option<&'static str> {
        match self {
            Template::Empty => None,
            Template::Attacker => Some(include_str!("../../../projects/attacker.hfsm.json")),
            Template::Goalie => Some(include_str!("../../../projects/goalie.hfsm.json")),
            Template::FieldPlayer => Some(include_str!("../../../projects/fieldplayer.hfsm.json")),
        }
    }

    /// The project for a new file named `name`.
    pub fn project(self, name: &str) -> Project {
        let Some(text) = self.text() else {
            return Project::new(name);
        };
        match Project::from_json(text, "template") {
            Ok(mut p) => {
                name.clone_into(&mut p.name);
                p
            }
            // The shipped projects are tested to load; never here.
            Err(_) => Project::new(name),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime::hfsm::validate::{Context, has_errors, validate};

    #[test]
    fn every_template_is_a_valid_project_named_after_the_file() {
        for t in Template::ALL {
            let p = t.project("mine");
            assert_eq!(p.name, "mine");
            let findings = validate(&p, &Context::default());
            assert!(!has_errors(&findings), "{t:?}: {findings:?}");
        }
        assert!(Template::Attacker.project("x").machine("Score").is_some());
        assert_eq!(Template::Empty.project("x").machines.len(), 1);
    }
}
