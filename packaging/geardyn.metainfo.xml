<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.geardyn.geardyn</id>
  <metadata_license>MIT</metadata_license>
  <project_license>MIT OR Apache-2.0</project_license>
  <name>geardyn</name>
  <summary>Explore the nonlinear dynamics of gear transmissions</summary>
  <description>
    <p>
      geardyn integrates the equations of an automated mechanical transmission, two gear pairs
      on two shafts with backlash, time-varying mesh stiffness and transmission error, and
      shows the motion live: the time history, the phase portrait, the Poincaré map, the
      spectrum, the bifurcation diagram, the Lyapunov exponent and the contact state.
    </p>
    <p>
      Sliders set the speed, backlash, damping and stiffness amplitude; periodic orbits are
      followed through folds and period doublings; regime maps and basins of attraction show
      where each behaviour lives. Lessons lead a class through the route to chaos, and every
      figure exports as PNG and CSV. The same engine runs headless from the command line.
    </p>
  </description>
  <launchable type="desktop-id">geardyn.desktop</launchable>
  <categories>
    <category>Education</category>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <url type="homepage">https://github.com/geardyn/geardyn</url>
  <url type="bugtracker">https://github.com/geardyn/geardyn/issues</url>
  <developer id="io.github.geardyn">
    <name>The geardyn developers</name>
  </developer>
  <screenshots>
    <screenshot type="default">
      <caption>The window: time history, phase portrait, Poincaré map, spectrum and the studies</caption>
      <image>https://raw.githubusercontent.com/geardyn/geardyn/main/assets/screenshot.png</image>
    </screenshot>
  </screenshots>
  <content_rating type="oars-1.1"/>
  <provides>
    <binary>geardyn</binary>
  </provides>
  <releases>
    <release version="0.1.0" date="2026-12-17">
      <description>
        <p>The engine as a crate of its own, a Python package, a portable archive with manual pages and shell completions.</p>
      </description>
    </release>
  </releases>
</component>
