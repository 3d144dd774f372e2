"""A registry of one family of models (sph/viscosity/, sph/diffusion/): the case's name -> the
model class. Registering a model also makes its name a choice of the family's case section, with
its keys (config/models.py)."""


class Registry:
    def __init__(self, family, *models):
        self.family, self.models = family, {}
        for model in models:
            self.register(model)

    def register(self, model):
        """Make `model` a choice of its family's `type`, with its keys."""
        self.family.register(model)
        self.models[model.name] = model
        return model

    def unregister(self, name):
        """Take a model back out (a test's own model, after the test)."""
        self.family.models.pop(name)
        return self.models.pop(name)

    def __getitem__(self, name):
        return self.models[name]

    def make(self, section, *args):
        """The model that the case's section names, built from it and `args`."""
        return self.models[section.type](section, *args)
