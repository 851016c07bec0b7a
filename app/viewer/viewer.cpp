// `sinew view`: a GLFW window with OpenGL 3.3 and Dear ImGui over a SimulationWorker. The
// render module draws the body into the window's context; the mouse (or a script, through
// the same MouseInput path) grabs surface vertices with spring handles.

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include <sinew/render/gl.hpp>  // before GLFW, which then includes no GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <Eigen/Geometry>
#include <fmt/format.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <sinew/optimization/linear_solver.hpp>
#include <sinew/render/image.hpp>
#include <sinew/render/offscreen_context.hpp>
#include <sinew/render/renderer.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/time_integration/time_integrator.hpp>

#include "../commands.hpp"
#include "picking.hpp"
#include "script.hpp"
#include "simulation_worker.hpp"
#include "view_command.hpp"

namespace sinew::app {
namespace {

/// The left button and the cursor, in window pixels: what the mouse or a script gives.
struct MouseInput {
    double x = 0, y = 0;
    bool down = false;
};

/// A camera orbiting a target: right button turns it, the wheel zooms, the middle button pans.
struct Orbit {
    Vec3 target, up, e1, e2;
    double distance = 1, yaw = 0, pitch = 0, fov = 30, radius = 1;

    Orbit(const render::Camera& c, const Vec3& world_up, double scene_radius)
        : target(c.target), up(world_up), fov(c.fov_y_degrees), radius(scene_radius)
    {
        e1 = up.cross(std::abs(up.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
        e2 = up.cross(e1);
        const Vec3 d = c.eye - c.target;
        distance = d.norm();
        pitch = std::asin(std::clamp(d.dot(up) / distance, -1.0, 1.0));
        yaw = std::atan2(d.dot(e2), d.dot(e1));
    }
    render::Camera camera() const
    {
        render::Camera c;
        c.target = target;
        c.eye = target + distance * (std::cos(pitch) * (std::cos(yaw) * e1 + std::sin(yaw) * e2) + std::sin(pitch) * up);
        c.up = up;
        c.fov_y_degrees = fov;
        c.near = std::max(distance - 6 * radius, distance * 1e-3);
        c.far = distance + 8 * radius;
        return c;
    }
};

Command command(Command::Kind kind)
{
    Command c;
    c.kind = kind;
    return c;
}

Points positions(const VecX& q)
{
    return Eigen::Map<const Points>(q.data(), q.size() / 3, 3);
}

/// The window's back buffer as an image (before the buffers are swapped).
render::Image read_back_buffer(int width, int height)
{
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    render::Image image(width, height);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* row = rgba.data() + 4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height - 1 - y);
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = row[4 * x + c];
    }
    return image;
}

/// A reference Young's modulus of the scene (its first constant one, else 3μ, else none).
double reference_youngs_modulus(const scene::Scene& scene)
{
    for (const scene::MaterialAssignment& m : scene.materials) {
        if (m.youngs_modulus && m.youngs_modulus->kind == scene::ScalarField::Kind::CONSTANT) return m.youngs_modulus->value;
        if (m.mu && m.mu->kind == scene::ScalarField::Kind::CONSTANT) return 3 * m.mu->value;
    }
    return 0;
}

bool editable_youngs_modulus(const scene::Scene& scene)
{
    return std::any_of(scene.materials.begin(), scene.materials.end(), [](const scene::MaterialAssignment& m) {
        return m.youngs_modulus && m.youngs_modulus->kind == scene::ScalarField::Kind::CONSTANT;
    });
}

/// Plays a script one frame at a time, driving a MouseInput and the worker.
struct ScriptPlayer {
    std::vector<ScriptAction> actions;
    std::size_t next = 0;
    MouseInput mouse;
    int frames_left = 0;
    int wait_goal = -1;
    double from_x = 0, from_y = 0;
    const ScriptAction* drag = nullptr;
    int drag_frame = 0;
    bool quit = false;
    std::optional<std::filesystem::path> screenshot;  // taken at the end of this frame

    /// Advances by one frame; `steps`: the newest snapshot's step count.
    void advance(int steps, SimulationWorker& worker, const std::optional<std::filesystem::path>& default_file)
    {
        screenshot.reset();
        for (;;) {
            if (frames_left > 0) {
                --frames_left;
                return;
            }
            if (wait_goal >= 0) {
                if (steps < wait_goal) return;
                wait_goal = -1;
            }
            if (drag != nullptr) {
                ++drag_frame;
                const double s = static_cast<double>(drag_frame) / std::max(drag->count, 1);
                mouse.x = from_x + s * (drag->x - from_x);
                mouse.y = from_y + s * (drag->y - from_y);
                if (drag_frame >= drag->count) drag = nullptr;
                return;
            }
            if (next == actions.size()) {
                quit = true;
                return;
            }
            const ScriptAction& a = actions[next++];
            switch (a.kind) {
            case ScriptAction::WAIT: wait_goal = steps + a.count; break;
            case ScriptAction::FRAMES: frames_left = a.count; break;
            case ScriptAction::PLAY: worker.send(command(Command::PLAY)); break;
            case ScriptAction::PAUSE: worker.send(command(Command::PAUSE)); break;
            case ScriptAction::STEP: worker.send(command(Command::STEP)); break;
            case ScriptAction::RESET: worker.send(command(Command::RESET)); break;
            case ScriptAction::PRESS:
                mouse = {a.x, a.y, true};
                return;  // the press takes this frame
            case ScriptAction::DRAG:
                from_x = mouse.x;
                from_y = mouse.y;
                drag = &a;
                drag_frame = 0;
                break;  // its first move comes next
            case ScriptAction::RELEASE:
                mouse.down = false;
                return;
            case ScriptAction::SCREENSHOT:
                if (!a.file.empty()) {
                    screenshot = a.file;
                } else if (default_file) {
                    screenshot = default_file;
                } else {
                    throw InputError(a.file, a.line, "screenshot without a file and no --screenshot given");
                }
                return;
            case ScriptAction::QUIT: quit = true; return;
            }
        }
    }
};

/// One grab of the mouse, for the report.
struct Grab {
    int vertex = -1;
    Vec3 grabbed_at = Vec3::Zero();  ///< the vertex's position when grabbed
    Vec3 target = Vec3::Zero();      ///< the last target it was pulled to
    Vec3 released_at = Vec3::Zero(); ///< the vertex's position when let go (or at the end)
};

nlohmann::json to_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

int view_command(const ViewArguments& arguments)
{
    const scene::Scene scene = scene::load_scene(arguments.scene);
    std::optional<ScriptPlayer> player;
    if (arguments.script) {
        player.emplace();
        player->actions = read_script(*arguments.script);
    }

    glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "GLFW error 0x%x: %s\n", code, text); });
    if (glfwInit() != GLFW_TRUE) {
        std::fprintf(stderr, "error: sinew view needs a display (none could be opened: is DISPLAY set? "
                             "Without one, run it under xvfb-run)\n");
        return EXIT_BAD_INPUT;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    const std::string title = "sinew view " + arguments.scene.filename().string();
    GLFWwindow* window = glfwCreateWindow(arguments.width, arguments.height, title.c_str(), nullptr, nullptr);
    if (window == nullptr) {
        glfwTerminate();
        std::fprintf(stderr, "error: sinew view could not open an OpenGL 3.3 window\n");
        return EXIT_BAD_INPUT;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(player ? 0 : 1);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // leave no imgui.ini behind
    ImGui::StyleColorsLight();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    int status = 0;
    std::vector<Grab> grabs;
    {
        SimulationWorker worker(scene, !arguments.paused);
        const Triangles& boundary = worker.boundary();
        Snapshot snap;
        worker.latest(snap);
        const VecX rest = snap.q;
        const Points rest_x = positions(rest);
        const Vec3 lo = rest_x.colwise().minCoeff();
        const Vec3 hi = rest_x.colwise().maxCoeff();
        const Vec3 up = scene.gravity.norm() > 0 ? Vec3(-scene.gravity.normalized()) : Vec3::UnitY();
        const double radius = std::max(0.5 * (hi - lo).norm(), 1e-9);

        int fb_width = 0, fb_height = 0;
        glfwGetFramebufferSize(window, &fb_width, &fb_height);
        std::unique_ptr<render::Renderer> renderer;
        Orbit orbit(render::view_of_box(lo, hi, static_cast<double>(fb_width) / std::max(fb_height, 1), up).camera, up,
                    radius);

        // The controls' values, sent to the worker when edited.
        double dt = scene.time.dt;
        const std::vector<std::string> integrators = time_integration::available_integrators();
        int integrator = static_cast<int>(std::find(integrators.begin(), integrators.end(), scene.time.integrator) -
                                          integrators.begin());
        const std::vector<std::string> solvers = optimization::available_linear_solvers();
        int solver = static_cast<int>(
            std::find(solvers.begin(), solvers.end(), scene.integrator_options.optimizer.linear_solver) -
            solvers.begin());
        if (solver >= static_cast<int>(solvers.size())) solver = 0;
        double youngs = reference_youngs_modulus(scene);
        const bool youngs_editable = editable_youngs_modulus(scene);
        // The grab's spring: about as stiff as the body is to a load spread over a fifth of it.
        const float stiffness_default = static_cast<float>(std::max(youngs, 1e3) * 2 * radius * 0.2);
        float stiffness = stiffness_default;
        bool screenshot_taken = false;
        bool color_by_displacement = true;

        MouseInput last_mouse;
        Grab grab;
        bool grabbing = false;
        Vec3 plane_normal = Vec3::UnitZ();

        while (glfwWindowShouldClose(window) == 0) {
            glfwPollEvents();
            worker.latest(snap);
            int w = 0, h = 0;
            glfwGetFramebufferSize(window, &w, &h);
            if (w < 16 || h < 16) {  // minimized
                glfwWaitEventsTimeout(0.1);
                continue;
            }
            if (!renderer || w != fb_width || h != fb_height) {
                fb_width = w;
                fb_height = h;
                renderer = std::make_unique<render::Renderer>(w, h, arguments.samples, render::UseCurrentContext{});
            }
            int window_width = 0, window_height = 0;
            glfwGetWindowSize(window, &window_width, &window_height);
            const double to_fb = static_cast<double>(fb_width) / std::max(window_width, 1);

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();

            if (player) {
                player->advance(snap.steps, worker, arguments.screenshot);
                if (player->quit) glfwSetWindowShouldClose(window, GLFW_TRUE);
            }
            // The mouse and the script meet here: one input path.
            const bool ui_has_mouse = !player && io.WantCaptureMouse;
            MouseInput mouse = player ? player->mouse : MouseInput{io.MousePos.x, io.MousePos.y, io.MouseDown[0]};
            const render::Camera camera = orbit.camera();
            const Vec3 forward = (camera.target - camera.eye).normalized();
            auto ray_at = [&](const MouseInput& m) { return pixel_ray(camera, m.x * to_fb, m.y * to_fb, fb_width, fb_height); };
            if (mouse.down && !last_mouse.down && !ui_has_mouse) {
                if (const auto pick = pick_vertex(ray_at(mouse), snap.q, boundary)) {
                    grab.vertex = pick->vertex;
                    grab.grabbed_at = snap.q.segment<3>(3 * pick->vertex);
                    grab.target = grab.grabbed_at;
                    plane_normal = forward;
                    grabbing = true;
                    Command c = command(Command::ATTACH);
                    c.vertex = grab.vertex;
                    c.target = grab.target;
                    c.stiffness = static_cast<double>(stiffness);
                    worker.send(c);
                }
            } else if (grabbing && mouse.down && (mouse.x != last_mouse.x || mouse.y != last_mouse.y)) {
                grab.target = on_plane(ray_at(mouse), grab.grabbed_at, plane_normal);
                Command c = command(Command::MOVE);
                c.target = grab.target;
                worker.send(c);
            } else if (grabbing && !mouse.down) {
                worker.send(command(Command::RELEASE));
                grab.released_at = snap.q.segment<3>(3 * grab.vertex);
                grabs.push_back(grab);
                grabbing = false;
            }
            last_mouse = mouse;
            if (!player && !io.WantCaptureMouse) {
                if (io.MouseDown[1]) {  // orbit
                    orbit.yaw -= 0.008 * io.MouseDelta.x;
                    orbit.pitch = std::clamp(orbit.pitch + 0.008 * io.MouseDelta.y, -1.5, 1.5);
                }
                if (io.MouseDown[2]) {  // pan in the view plane
                    const Vec3 right = forward.cross(up).normalized();
                    const Vec3 screen_up = right.cross(forward);
                    const double scale = 2 * orbit.distance * std::tan(orbit.fov * std::numbers::pi / 360) / fb_height;
                    orbit.target += scale * to_fb * (-io.MouseDelta.x * right + io.MouseDelta.y * screen_up);
                }
                if (io.MouseWheel != 0) orbit.distance *= std::pow(0.9, io.MouseWheel);
            }

            // The control panel.
            ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
            ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
            ImGui::Begin("Sinew");
            ImGui::Text("t = %.4f s, step %d (%.1f ms)", snap.t, snap.steps, 1e3 * snap.step_seconds);
            if (ImGui::Button(snap.playing ? "Pause" : "Play"))
                worker.send(command(snap.playing ? Command::PAUSE : Command::PLAY));
            ImGui::SameLine();
            if (ImGui::Button("Step")) worker.send(command(Command::STEP));
            ImGui::SameLine();
            if (ImGui::Button("Reset")) worker.send(command(Command::RESET));
            bool rebuild = false;
            ImGui::InputDouble("dt (s)", &dt, 0, 0, "%.2e");
            rebuild |= ImGui::IsItemDeactivatedAfterEdit();
            if (ImGui::BeginCombo("integrator", integrators[static_cast<std::size_t>(integrator)].c_str())) {
                for (int i = 0; i < static_cast<int>(integrators.size()); ++i)
                    if (ImGui::Selectable(integrators[static_cast<std::size_t>(i)].c_str(), i == integrator)) {
                        integrator = i;
                        rebuild = true;
                    }
                ImGui::EndCombo();
            }
            if (ImGui::BeginCombo("linear solver", solvers[static_cast<std::size_t>(solver)].c_str())) {
                for (int i = 0; i < static_cast<int>(solvers.size()); ++i)
                    if (ImGui::Selectable(solvers[static_cast<std::size_t>(i)].c_str(), i == solver)) {
                        solver = i;
                        rebuild = true;
                    }
                ImGui::EndCombo();
            }
            if (youngs_editable) {
                ImGui::InputDouble("E (Pa)", &youngs, 0, 0, "%.3e");
                rebuild |= ImGui::IsItemDeactivatedAfterEdit();
            } else {
                ImGui::TextDisabled("E: not a constant Young's modulus here");
            }
            if (rebuild && dt > 0) {
                Command c = command(Command::SET_PARAMETERS);
                c.dt = dt;
                c.integrator = integrators[static_cast<std::size_t>(integrator)];
                c.linear_solver = solvers[static_cast<std::size_t>(solver)];
                c.youngs_modulus = youngs_editable ? youngs : 0;
                worker.send(c);
            }
            ImGui::SliderFloat("grab k (N/m)", &stiffness, 1e-2f * stiffness_default, 1e2f * stiffness_default, "%.3g",
                               ImGuiSliderFlags_Logarithmic);
            ImGui::Checkbox("colour by displacement", &color_by_displacement);
            if (!snap.message.empty()) ImGui::TextWrapped("%s", snap.message.c_str());
            ImGui::Separator();
            for (std::size_t i = 0; i < snap.term_names.size() && i < snap.history.size(); ++i) {
                const std::vector<float>& values = snap.history[i];
                const std::string overlay =
                    values.empty() ? std::string() : fmt::format("{:.4g} J", static_cast<double>(values.back()));
                ImGui::PlotLines(snap.term_names[i].c_str(), values.data(), static_cast<int>(values.size()), 0,
                                 overlay.c_str(), FLT_MAX, FLT_MAX, ImVec2(0, 50));
            }
            ImGui::TextDisabled("left: drag a vertex  right: orbit  middle: pan  wheel: zoom");
            ImGui::End();

            // The body and the spring of a grab.
            render::Surface surface;
            surface.x = positions(snap.q);
            surface.F = boundary;
            render::ColorScale color_scale;
            if (color_by_displacement) {
                surface.values = (surface.x - rest_x).rowwise().norm();
                color_scale.max = std::max(surface.values.maxCoeff(), 1e-3 * radius);
            }
            render::View view;
            view.camera = camera;
            view.up = up;
            view.lo = lo.cwiseMin(Vec3(surface.x.colwise().minCoeff()));
            view.hi = hi.cwiseMax(Vec3(surface.x.colwise().maxCoeff()));
            if (snap.grabbed_vertex >= 0) {
                const Eigen::Matrix4d m = camera.projection(static_cast<double>(fb_width) / fb_height) * camera.view();
                auto screen = [&](const Vec3& p) {
                    const Eigen::Vector4d c = m * Eigen::Vector4d(p.x(), p.y(), p.z(), 1);
                    return ImVec2(static_cast<float>((c.x() / c.w() + 1) / 2 * fb_width / to_fb),
                                  static_cast<float>((1 - c.y() / c.w()) / 2 * fb_height / to_fb));
                };
                const ImVec2 a = screen(snap.q.segment<3>(3 * snap.grabbed_vertex));
                const ImVec2 b = screen(snap.target);
                ImGui::GetForegroundDrawList()->AddLine(a, b, IM_COL32(30, 60, 200, 255), 2.0f);
                ImGui::GetForegroundDrawList()->AddCircleFilled(b, 4.0f, IM_COL32(30, 60, 200, 255));
            }
            renderer->present(surface, view, color_scale);
            glViewport(0, 0, fb_width, fb_height);
            ImGui::Render();
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            if (player && player->screenshot) {
                render::write_png(*player->screenshot, read_back_buffer(fb_width, fb_height));
                screenshot_taken = true;
            } else if (player && player->quit && !screenshot_taken && arguments.screenshot) {
                // A script without a screenshot action: its last frame.
                render::write_png(*arguments.screenshot, read_back_buffer(fb_width, fb_height));
                screenshot_taken = true;
            }
            glfwSwapBuffers(window);
        }
        worker.latest(snap);
        if (grabbing) {
            grab.released_at = snap.q.segment<3>(3 * grab.vertex);
            grabs.push_back(grab);
        }
        if (arguments.report) {
            nlohmann::json report;
            report["steps"] = snap.steps;
            report["time"] = snap.t;
            report["message"] = snap.message;
            nlohmann::json list = nlohmann::json::array();
            for (const Grab& g : grabs)
                list.push_back({{"vertex", g.vertex},
                                {"rest", to_json(rest.segment<3>(3 * g.vertex))},
                                {"grabbed_at", to_json(g.grabbed_at)},
                                {"target", to_json(g.target)},
                                {"released_at", to_json(g.released_at)},
                                {"final", to_json(snap.q.segment<3>(3 * g.vertex))}});
            report["grabs"] = list;
            std::ofstream out(*arguments.report);
            out << report.dump(2) << "\n";
            if (!out) {
                std::fprintf(stderr, "error: cannot write %s\n", arguments.report->string().c_str());
                status = EXIT_BAD_INPUT;
            }
        }
        renderer.reset();  // while its context is current
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}

}  // namespace sinew::app
