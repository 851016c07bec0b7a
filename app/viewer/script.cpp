#include "script.hpp"

#include <fstream>
#include <sstream>

#include <sinew/common/error.hpp>

namespace sinew::app {

std::vector<ScriptAction> read_script(const std::filesystem::path& path)
{
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "cannot open the script");
    std::vector<ScriptAction> actions;
    std::string text;
    int line = 0;
    while (std::getline(in, text)) {
        ++line;
        if (const auto hash = text.find('#'); hash != std::string::npos) text.resize(hash);
        std::istringstream words(text);
        std::string word;
        if (!(words >> word)) continue;
        ScriptAction a;
        a.line = line;
        auto bad = [&](const std::string& why) {
            throw InputError(path, line, why);
        };
        auto number = [&](auto& value, const char* what) {
            if (!(words >> value)) bad(word + " needs " + what);
        };
        if (word == "wait") {
            a.kind = ScriptAction::WAIT;
            number(a.count, "a number of steps");
        } else if (word == "frames") {
            a.kind = ScriptAction::FRAMES;
            number(a.count, "a number of frames");
        } else if (word == "play") {
            a.kind = ScriptAction::PLAY;
        } else if (word == "pause") {
            a.kind = ScriptAction::PAUSE;
        } else if (word == "step") {
            a.kind = ScriptAction::STEP;
        } else if (word == "reset") {
            a.kind = ScriptAction::RESET;
        } else if (word == "press") {
            a.kind = ScriptAction::PRESS;
            number(a.x, "x y");
            number(a.y, "x y");
        } else if (word == "drag") {
            a.kind = ScriptAction::DRAG;
            number(a.x, "x y frames");
            number(a.y, "x y frames");
            number(a.count, "x y frames");
        } else if (word == "release") {
            a.kind = ScriptAction::RELEASE;
        } else if (word == "screenshot") {
            a.kind = ScriptAction::SCREENSHOT;
            std::string file;
            if (words >> file) a.file = file;
        } else if (word == "quit") {
            a.kind = ScriptAction::QUIT;
        } else {
            bad("unknown action '" + word +
                "' (the actions are wait, frames, play, pause, step, reset, press, drag, release, screenshot, quit)");
        }
        if (a.count < 0) bad("a negative count");
        std::string extra;
        if (words >> extra) bad("unexpected '" + extra + "' after " + word);
        actions.push_back(a);
    }
    return actions;
}

}  // namespace sinew::app
