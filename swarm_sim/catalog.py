"""What this installation offers (``swarm-sim list``): vehicle models, controllers and shipped
scenarios, each with where it comes from and its description as plain text.

An entry's ``origin`` is ``built-in`` (shipped with swarm-sim), ``SWARM_SIM_MODELS`` (a model
folder found there), ``installed: <distribution>`` (a controller declared by an installed
package's entry point) or ``module <name>`` (a controller registered by a module imported some
other way).
"""

from __future__ import annotations

import re
import textwrap
from dataclasses import dataclass

# reST markup in docstrings: :role:`text` -> text, ``code`` -> code, `text` -> text, **b** -> b
_ROLE = re.compile(r":[a-z:]+:`(~?)([^`]*)`")
_LITERAL = re.compile(r"``([^`]*)``")
_INTERPRETED = re.compile(r"`([^`]*)`")
_EMPHASIS = re.compile(r"\*\*([^*]*)\*\*|\*([^*]*)\*")


@dataclass
class Entry:
    kind: str  # "model", "controller" or "scenario"
    name: str
    origin: str
    text: str  # the whole description, plain text, paragraphs separated by blank lines
    detail: str = ""  # a short tag shown beside the name (a model's adapter)

    @property
    def summary(self) -> str:
        """The description's first paragraph on one line."""
        return " ".join(self.text.split("\n\n")[0].split())


def plain(text: str) -> str:
    """A docstring or YAML description as plain text: reST roles, literals and emphasis
    unwrapped, each paragraph's lines joined, paragraphs kept apart by a blank line."""
    text = _ROLE.sub(lambda m: m.group(2).split(".")[-1] if m.group(1) else m.group(2), text)
    text = _LITERAL.sub(r"\1", text)
    text = _INTERPRETED.sub(r"\1", text)
    text = _EMPHASIS.sub(lambda m: m.group(1) or m.group(2), text)
    paragraphs = [" ".join(p.split()) for p in re.split(r"\n\s*\n", textwrap.dedent(text).strip())]
    return "\n\n".join(p for p in paragraphs if p)


def one_line(text: str, width: int) -> str:
    """The text cut at a word boundary to at most ``width`` characters, with an ellipsis if cut."""
    return textwrap.shorten(" ".join(text.split()), width=max(width, 10), placeholder=" ...")


def models() -> list[Entry]:
    from swarm_sim import models as registry

    out = []
    for name, folder in registry.model_dirs().items():
        root = registry.load_model(name)
        texts = registry.texts(root)
        origin = "built-in" if folder.parent == registry.MODELS_DIR else f"SWARM_SIM_MODELS: {folder.parent}"
        readme = folder / "README.md"
        text = _readme_text(readme.read_text()) if readme.is_file() else ""
        out.append(Entry("model", name, origin, text, texts.get("adapter", "?")))
    return out


def _readme_text(markdown: str) -> str:
    """A model README's first prose paragraph (after its title)."""
    for block in re.split(r"\n\s*\n", markdown):
        block = block.strip()
        if block and not block.startswith(("#", "|", "```", "<", "!")):
            return plain(block)
    return ""


def controllers() -> list[Entry]:
    from swarm_sim import plugins

    return [Entry("controller", name, plugins.origin(cls), plain(cls.__doc__ or ""))
            for name, cls in sorted(plugins.available().items())]


def scenarios() -> list[Entry]:
    from swarm_sim.scenario import ScenarioError, load_scenario
    from swarm_sim.scenarios import shipped

    out = []
    for name, path in shipped().items():
        try:
            text = plain(load_scenario(path).description)
        except ScenarioError as exc:
            text = f"INVALID: {exc}"
        out.append(Entry("scenario", name, "built-in", text))
    return out


KINDS = ("models", "controllers", "scenarios")


def entries(kind: str) -> list[Entry]:
    """The entries of one of :data:`KINDS`."""
    return {"models": models, "controllers": controllers, "scenarios": scenarios}[kind]()
