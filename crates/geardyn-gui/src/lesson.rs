//! A lesson under way: the bar above the plots with the step's title, its text and Next /
//! Back, and the frame around the panel the step is about ([`geardyn::lessons`]).

use egui::{RichText, Ui};

use geardyn::lessons::Lesson;

use super::panels::PanelId;
use crate::command::Command;

/// A lesson and the step it is at.
#[derive(Debug, Clone, PartialEq)]
pub struct LessonState {
    /// The lesson.
    pub lesson: Lesson,
    /// The step shown, from 0.
    pub step: usize,
}

impl LessonState {
    /// The panel the current step is about.
    #[must_use]
    pub fn panel(&self) -> Option<PanelId> {
        let word = &self.lesson.steps.get(self.step)?.panel;
        <PanelId as geardyn::schema::Choice>::VARIANTS
            .iter()
            .copied()
            .find(|p| geardyn::schema::Choice::word(*p) == word.as_str())
    }
}

/// The lesson bar: where the lesson is, what to look at, Back / Next / End.
pub fn bar(ui: &mut Ui, state: &LessonState) -> Command {
    let mut command = Command::Nothing;
    let (lesson, k) = (&state.lesson, state.step);
    let Some(step) = lesson.steps.get(k) else {
        return command;
    };
    let n = lesson.steps.len();
    ui.horizontal(|ui| {
        ui.label(RichText::new(format!("Lesson: {}", lesson.title)).strong());
        ui.separator();
        ui.label(RichText::new(format!("step {} of {n}: {}", k + 1, step.title)).strong());
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            if ui
                .button("End lesson")
                .on_hover_text("Close the lesson")
                .clicked()
            {
                command = Command::EndLesson;
            }
            let next = ui.add_enabled(k + 1 < n, egui::Button::new("Next"));
            if next.on_hover_text("The next step (Page Down)").clicked() {
                command = Command::LessonStep(k + 1);
            }
            let back = ui.add_enabled(k > 0, egui::Button::new("Back"));
            if back.on_hover_text("The step before (Page Up)").clicked() {
                command = Command::LessonStep(k - 1);
            }
        });
    });
    ui.label(&step.text);
    // A presenter's remote sends Page Down / Page Up.
    if !ui.ctx().egui_wants_keyboard_input() {
        let (down, up) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::PageDown),
                i.key_pressed(egui::Key::PageUp),
            )
        });
        if down && k + 1 < n {
            command = Command::LessonStep(k + 1);
        } else if up && k > 0 {
            command = Command::LessonStep(k - 1);
        }
    }
    command
}

/// Frames the rect of `panel` (among `rects`, the cells drawn this frame) so the class sees
/// which panel the step is about: outside the cell, in the gap between cells (drawn inside,
/// it covered the y-axis label and the first letters of the panel's text).
pub fn highlight(ctx: &egui::Context, rects: &[(PanelId, egui::Rect)], panel: PanelId) {
    let Some((_, rect)) = rects.iter().find(|(id, _)| *id == panel) else {
        return;
    };
    let painter = ctx.layer_painter(egui::LayerId::new(
        egui::Order::Foreground,
        egui::Id::unique("lesson_highlight"),
    ));
    let colour = ctx.global_style().visuals.selection.bg_fill;
    painter.rect_stroke(
        rect.expand(1.0),
        4.0,
        egui::Stroke::new(3.0, colour),
        egui::StrokeKind::Outside,
    );
}
