//! The frame's layout: the toolbar, the status strip, the controls, the teaching panel, the
//! plot panels and the help window, each returning its command.

use super::super::lesson::LessonState;
use super::super::panels::Arrangement;
use super::{App, snapshot, toolbar};
use crate::command::{Command, Commands};
use crate::views::Snapshot;

impl App {
    /// Draws every panel and returns their commands, in the order they were given.
    pub(super) fn layout(&mut self, ui: &mut egui::Ui) -> Commands {
        let mut commands = Commands::from(
            egui::Panel::top("toolbar")
                .show(ui, |ui| {
                    toolbar::toolbar(ui, &self.settings, &self.scenario)
                })
                .inner,
        );
        if let Some(state) = &self.lesson {
            commands.push(
                egui::Panel::top("lesson")
                    .show(ui, |ui| super::super::lesson::bar(ui, state))
                    .inner,
            );
        }
        let Self {
            side,
            panels,
            panel_rects,
            settings,
            scenario,
            live,
            messages,
            worker,
            lesson,
            ..
        } = self;
        let snap = snapshot(settings, scenario, live, messages, worker.generation());
        commands.push(
            egui::Panel::bottom("status")
                .show(ui, |ui| side.status.ui(ui, &snap))
                .inner,
        );
        commands.append(
            egui::Panel::left("controls")
                .resizable(true)
                .default_size(340.0)
                // Narrower, a slider row's label and slider would overlap.
                .size_range(300.0..=560.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .show(ui, |ui| side.controls.ui(ui, &snap))
                        .inner
                })
                .inner,
        );
        if settings.show_teaching {
            // Bounded, so its text wraps (and its equations scroll) instead of widening the
            // panel over the plots.
            egui::Panel::right("teaching")
                .resizable(true)
                .default_size(320.0)
                .size_range(260.0..=520.0)
                .show(ui, |ui| side.teaching.ui(ui, running_models(&snap)));
        }
        let arrangement = Arrangement {
            bifurcation: settings.show_bifurcation,
            maximized: settings.maximized,
        };
        commands.append(
            egui::CentralPanel::default()
                .show(ui, |ui| panels.layout(ui, &snap, arrangement, panel_rects))
                .inner,
        );
        if let Some(panel) = lesson.as_ref().and_then(LessonState::panel) {
            super::super::lesson::highlight(ui.ctx(), panel_rects, panel);
        }
        if settings.show_help {
            let mut open = true;
            let clicked = egui::Window::new("Help")
                .open(&mut open)
                .default_width(420.0)
                .show(ui.ctx(), |ui| side.help.ui(ui))
                .and_then(|shown| shown.inner);
            commands.push(clicked.unwrap_or(Command::Nothing));
            if !open {
                commands.push(Command::ShowHelp(false));
            }
        }
        commands
    }
}

/// The models the live runs integrate (the scenario's before its first run starts).
fn running_models(snap: &Snapshot<'_>) -> Vec<geardyn::model::ModelKind> {
    let kinds: Vec<_> = snap
        .runs
        .iter()
        .map(|r| r.info.coefficients.model)
        .collect();
    if kinds.is_empty() {
        vec![geardyn::model::ModelKind::of(&snap.scenario.params)]
    } else {
        kinds
    }
}
